// CAN / CAN FD segmentation and reassembly: loss, duplication, reordering, interleaving, padding.
#include <gtest/gtest.h>

#include <random>

#include "sov/belt/can.hpp"
#include "test_util.hpp"

namespace sov::belt {
namespace {

using test::Bytes;
using Segments = std::vector<Bytes>;

Segments segment(const Bytes& frame, std::size_t mtu) {
  Segments out;
  CanSegmenter s(frame, mtu);
  Bytes buf(kCanFdMtu);
  for (;;) {
    const auto r = s.next(buf);
    EXPECT_TRUE(r.ok());
    if (r.value == 0) break;
    out.emplace_back(buf.begin(), buf.begin() + r.value);
  }
  EXPECT_TRUE(s.done());
  return out;
}

// Pushes the segments into one channel and returns the frames that came out.
std::vector<Bytes> reassemble(CanChannel& ch, const Segments& segs) {
  std::vector<Bytes> frames;
  for (const Bytes& s : segs) {
    if (ch.push(s) == CanChannel::Event::kFrame) frames.emplace_back(ch.frame().begin(), ch.frame().end());
  }
  return frames;
}

// The segments with segment `dup` delivered twice in a row (vector::insert of a vector<vector> trips
// a GCC 12 -Warray-bounds false positive at -O3).
Segments with_duplicate(const Segments& in, std::size_t dup) {
  Segments out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    out.push_back(in[i]);
    if (i == dup) out.push_back(in[i]);
  }
  return out;
}

TEST(BeltCan, DlcTable) {
  EXPECT_EQ(can_dlc_to_len(8), 8u);
  EXPECT_EQ(can_dlc_to_len(9), 12u);
  EXPECT_EQ(can_dlc_to_len(15), 64u);
  EXPECT_EQ(can_len_to_dlc(0), 0);
  EXPECT_EQ(can_len_to_dlc(9), 9);
  EXPECT_EQ(can_len_to_dlc(33), 14);
  EXPECT_EQ(can_len_to_dlc(64), 15);
}

TEST(BeltCan, GoldenClassicSegments) {
  const Bytes f = test::encode_vec(0x0102, Heartbeat{0x12345678, HostState::kRunning, 1, 1});
  const Segments segs = segment(f, kCanClassicMtu);
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs[0], (Bytes{0x80, 0x53, 0x56, 0x01, 0x02, 0x02, 0x01, 0x07}));
  EXPECT_EQ(segs[1], (Bytes{0x01, 0x00, 0x78, 0x56, 0x34, 0x12, 0x01, 0x01}));
  EXPECT_EQ(segs[2], (Bytes{0x42, 0x01, 0x20, 0x9F}));
}

TEST(BeltCan, FullSceneSegmentCounts) {
  std::mt19937 rng(5);
  const Bytes f = test::encode_vec(1, test::random_scene(rng, kMaxObjects));
  ASSERT_EQ(f.size(), 539u);
  const Segments classic = segment(f, kCanClassicMtu);
  EXPECT_EQ(classic.size(), 77u);  // 539 / 7, exactly full frames
  EXPECT_EQ(classic.size(), can_segment_count(f.size(), kCanClassicMtu));
  EXPECT_EQ(classic.back().size(), 8u);
  const Segments fd = segment(f, kCanFdMtu);
  EXPECT_EQ(fd.size(), 9u);
  EXPECT_EQ(fd.back().size(), 48u);  // 1 + 35 bytes padded to the next DLC length
  EXPECT_EQ(fd.back()[47], kCanFdPadding);
  EXPECT_EQ(fd[3][0], 0x03);
  for (const std::size_t mtu : {kCanClassicMtu, kCanFdMtu}) {
    CanChannel ch;
    const auto frames = reassemble(ch, mtu == kCanFdMtu ? fd : classic);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0], f);
  }
}

// Worst-case classic CAN frame length, 11-bit id, n data bytes, incl. stuffing and IFS (Davis et al.).
constexpr std::size_t can_bits(std::size_t n) {
  return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

std::size_t bus_bits(const Bytes& frame) {
  std::size_t bits = 0;
  for (const Bytes& seg : segment(frame, kCanClassicMtu)) bits += can_bits(seg.size());
  return bits;
}

TEST(BeltCan, BandwidthBudgetOfTheSpec) {
  std::mt19937 rng(11);
  EXPECT_EQ(can_bits(8), 135u);
  const std::size_t scene = bus_bits(test::encode_vec(1, test::random_scene(rng, kMaxObjects)));
  const std::size_t heartbeat = bus_bits(test::heartbeat_frame(1));
  const std::size_t status = bus_bits(test::encode_vec(1, BeltStatus{}));
  EXPECT_EQ(scene, 10395u);
  EXPECT_EQ(heartbeat, 365u);
  EXPECT_EQ(status, 770u);
  const std::size_t load = 15 * scene + 5 * heartbeat + 1 * status;  // bit/s
  EXPECT_EQ(load, 158520u);
  EXPECT_LE(load * 2, 500000u);  // at least 50 % headroom at 500 kbit/s
}

TEST(BeltCan, IndexWrapsAfter64Segments) {
  std::mt19937 rng(6);
  const Bytes f = test::encode_vec(1, test::random_scene(rng, kMaxObjects));
  const Segments segs = segment(f, kCanClassicMtu);
  EXPECT_EQ(segs[64][0] & kPciIndexMask, 0);
  EXPECT_EQ(segs[64][0] & kPciSot, 0);
  CanChannel ch;
  EXPECT_EQ(reassemble(ch, segs).size(), 1u);
}

TEST(BeltCan, LostSegmentDropsTransferNextOneArrives) {
  const Bytes a = test::heartbeat_frame(1), b = test::heartbeat_frame(2);
  for (const std::size_t lost : {0u, 1u, 2u}) {
    Segments segs = segment(a, kCanClassicMtu);
    segs.erase(segs.begin() + lost);
    const Segments next = segment(b, kCanClassicMtu);
    segs.insert(segs.end(), next.begin(), next.end());
    CanChannel ch;
    const auto frames = reassemble(ch, segs);
    ASSERT_EQ(frames.size(), 1u) << lost;
    EXPECT_EQ(frames[0], b);
  }
}

TEST(BeltCan, DuplicatedSegmentIsIgnored) {
  const Bytes a = test::heartbeat_frame(1);
  for (std::size_t dup = 0; dup < 3; ++dup) {
    const Segments segs = with_duplicate(segment(a, kCanClassicMtu), dup);
    CanChannel ch;
    const auto frames = reassemble(ch, segs);
    ASSERT_EQ(frames.size(), 1u) << dup;
    EXPECT_EQ(frames[0], a);
  }
  const Segments segs = with_duplicate(segment(a, kCanClassicMtu), 1);
  CanChannel ch;
  (void)reassemble(ch, segs);
  EXPECT_EQ(ch.stats().duplicates, 1u);
}

TEST(BeltCan, OutOfOrderSegmentsAreRejected) {
  std::mt19937 rng(7);
  const Bytes a = test::encode_vec(1, test::random_scene(rng, 3));
  Segments segs = segment(a, kCanClassicMtu);
  std::swap(segs[2], segs[3]);
  const Segments next = segment(test::heartbeat_frame(2), kCanClassicMtu);
  segs.insert(segs.end(), next.begin(), next.end());
  CanChannel ch;
  const auto frames = reassemble(ch, segs);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], test::heartbeat_frame(2));
  EXPECT_EQ(ch.stats().sequence_errors, 1u);
  EXPECT_GE(ch.stats().orphans, 1u);
}

TEST(BeltCan, BitFlipInsideSegmentFailsCrc) {
  const Bytes a = test::heartbeat_frame(1);
  Segments segs = segment(a, kCanClassicMtu);
  segs[1][4] ^= 0x01;
  CanChannel ch;
  EXPECT_TRUE(reassemble(ch, segs).empty());
  EXPECT_EQ(ch.last_error(), Error::kBadCrc);
  EXPECT_EQ(reassemble(ch, segment(a, kCanClassicMtu)).size(), 1u);
}

TEST(BeltCan, MissingEotAndEarlyEotAreErrors) {
  const Bytes a = test::heartbeat_frame(1);
  Segments segs = segment(a, kCanClassicMtu);
  segs[2][0] &= static_cast<std::uint8_t>(~kPciEot);
  CanChannel ch;
  EXPECT_TRUE(reassemble(ch, segs).empty());
  segs = segment(a, kCanClassicMtu);
  segs[1][0] |= kPciEot;
  EXPECT_TRUE(reassemble(ch, segs).empty());
  EXPECT_EQ(ch.push({}), CanChannel::Event::kError);  // DLC 0
  EXPECT_EQ(reassemble(ch, segment(a, kCanClassicMtu)).size(), 1u);
}

TEST(BeltCan, NewStartAbortsStalledTransfer) {
  std::mt19937 rng(8);
  const Bytes a = test::encode_vec(1, test::random_scene(rng, 5));
  Segments segs = segment(a, kCanFdMtu);
  segs.pop_back();
  const Segments b = segment(test::heartbeat_frame(2), kCanFdMtu);
  ASSERT_EQ(b.size(), 1u);  // a 17-byte frame fits one FD frame
  EXPECT_EQ(b[0].size(), 20u);
  segs.insert(segs.end(), b.begin(), b.end());
  CanChannel ch;
  const auto frames = reassemble(ch, segs);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], test::heartbeat_frame(2));
  EXPECT_EQ(ch.stats().aborted, 1u);
}

TEST(BeltCan, InterleavedIdsReassembleIndependently) {
  std::mt19937 rng(9);
  const Bytes scene = test::encode_vec(1, test::random_scene(rng, kMaxObjects));
  const Bytes hb = test::heartbeat_frame(2);
  const Segments s1 = segment(scene, kCanClassicMtu), s2 = segment(hb, kCanClassicMtu);
  CanReassembler<2> r;
  std::vector<std::pair<std::uint32_t, Bytes>> got;
  std::size_t j = 0;
  for (std::size_t i = 0; i < s1.size(); ++i) {
    if (r.push(kCanIdHostScene, s1[i]) == CanChannel::Event::kFrame)
      got.emplace_back(r.frame_id(), Bytes(r.frame().begin(), r.frame().end()));
    if (i % 10 == 5 && j < s2.size()) {
      if (r.push(kCanIdHostControl, s2[j++]) == CanChannel::Event::kFrame)
        got.emplace_back(r.frame_id(), Bytes(r.frame().begin(), r.frame().end()));
    }
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], std::make_pair(kCanIdHostControl, hb));
  EXPECT_EQ(got[1], std::make_pair(kCanIdHostScene, scene));
}

TEST(BeltCan, ReassemblerIgnoresOrphansAndRecyclesChannels) {
  CanReassembler<1> r;
  const Segments a = segment(test::heartbeat_frame(1), kCanClassicMtu);
  EXPECT_EQ(r.push(0x300, a[1]), CanChannel::Event::kNone);  // continuation of an unknown transfer
  for (const Bytes& s : a) (void)r.push(0x300, s);
  int frames = 0;
  for (const Bytes& s : a) frames += r.push(0x301, s) == CanChannel::Event::kFrame;
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(r.frame_id(), 0x301u);
}

TEST(BeltCan, RandomRoundTripsBothMtus) {
  std::mt19937 rng(10);
  for (int i = 0; i < 300; ++i) {
    const Bytes f = test::encode_vec(static_cast<std::uint16_t>(i), test::random_scene(rng, rng() % 33));
    for (const std::size_t mtu : {kCanClassicMtu, std::size_t{16}, kCanFdMtu}) {
      CanChannel ch;
      const auto frames = reassemble(ch, segment(f, mtu));
      ASSERT_EQ(frames.size(), 1u);
      ASSERT_EQ(frames[0], f);
    }
  }
}

}  // namespace
}  // namespace sov::belt

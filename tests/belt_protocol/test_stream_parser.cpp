// Raw-stream parser: chunking at every split point, truncation, garbage and bit errors.
#include <gtest/gtest.h>

#include <random>

#include "sov/belt/stream_parser.hpp"
#include "test_util.hpp"

namespace sov::belt {
namespace {

using test::Bytes;

// Feeds `stream` in chunks of `chunk` bytes and returns the decoded sequence numbers in order; with
// `idle_at_end` the link then goes idle (flush).
std::vector<std::uint16_t> parse(StreamParser& p, const Bytes& stream, std::size_t chunk,
                                 bool idle_at_end = true) {
  std::vector<std::uint16_t> seqs;
  std::span<const std::uint8_t> rest(stream);
  Message m;
  auto drain = [&](bool idle) {
    std::span<const std::uint8_t> f;
    while (idle ? p.flush(f) : p.next(f)) {
      EXPECT_TRUE(decode(f, m).ok());
      seqs.push_back(m.seq);
    }
  };
  while (!rest.empty()) {
    const std::size_t n = p.push(rest.first(std::min(chunk, rest.size())));
    rest = rest.subspan(n);
    drain(false);
  }
  if (idle_at_end) drain(true);
  return seqs;
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& b : parts) out.insert(out.end(), b.begin(), b.end());
  return out;
}

TEST(BeltStreamParser, EverySplitPointOfTwoFrames) {
  std::mt19937 rng(7);
  const Bytes a = test::encode_vec(1, test::random_scene(rng, 5));
  const Bytes b = test::heartbeat_frame(2);
  const Bytes stream = concat({a, b});
  for (std::size_t split = 0; split <= stream.size(); ++split) {
    StreamParser p;
    std::vector<std::uint16_t> seqs =
        parse(p, Bytes(stream.begin(), stream.begin() + split), stream.size(), false);
    const std::vector<std::uint16_t> tail =
        parse(p, Bytes(stream.begin() + split, stream.end()), stream.size());
    seqs.insert(seqs.end(), tail.begin(), tail.end());
    ASSERT_EQ(seqs, (std::vector<std::uint16_t>{1, 2})) << "split " << split;
  }
}

TEST(BeltStreamParser, ByteAtATimeAndLargeChunks) {
  std::mt19937 rng(8);
  Bytes stream;
  std::vector<std::uint16_t> want;
  for (std::uint16_t i = 0; i < 20; ++i) {
    const Bytes f = test::encode_vec(i, test::random_scene(rng, kMaxObjects));
    stream.insert(stream.end(), f.begin(), f.end());
    want.push_back(i);
  }
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{64}, std::size_t{5000}}) {
    StreamParser p;
    EXPECT_EQ(parse(p, stream, chunk), want) << "chunk " << chunk;
    EXPECT_EQ(p.stats().frames, 20u);
    EXPECT_EQ(p.stats().bytes_discarded, 0u);
  }
}

TEST(BeltStreamParser, GarbageBeforeAndBetweenFrames) {
  const Bytes garbage = {0x00, 0x53, 0x53, 0x56, 0xFF, 0x53, 0x01, 0x56, 0x53, 0x56, 0x01};
  const Bytes stream = concat({garbage, test::heartbeat_frame(1), garbage, test::heartbeat_frame(2), garbage,
                               test::heartbeat_frame(3)});
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
    StreamParser p;
    EXPECT_EQ(parse(p, stream, chunk), (std::vector<std::uint16_t>{1, 2, 3})) << chunk;
    EXPECT_GT(p.stats().bytes_discarded, 0u);
  }
}

TEST(BeltStreamParser, TruncatedFrameThenValidFrame) {
  std::mt19937 rng(9);
  const Bytes a = test::encode_vec(1, test::random_scene(rng, 10));
  const Bytes b = test::encode_vec(2, test::random_scene(rng, 3));
  for (std::size_t cut = 1; cut < a.size(); ++cut) {
    StreamParser p;
    const Bytes stream = concat({Bytes(a.begin(), a.begin() + cut), b, test::heartbeat_frame(3)});
    const auto seqs = parse(p, stream, 17);
    ASSERT_EQ(seqs, (std::vector<std::uint16_t>{2, 3})) << "cut " << cut;
  }
}

TEST(BeltStreamParser, SingleBitFlipRejectedAndNextFrameDelivered) {
  std::mt19937 rng(10);
  const Bytes a = test::encode_vec(1, test::random_scene(rng, 4));
  const Bytes b = test::heartbeat_frame(2);
  for (std::size_t bit = 0; bit < a.size() * 8; ++bit) {
    Bytes bad = a;
    bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    StreamParser p;
    const Bytes stream = concat({bad, b, test::heartbeat_frame(3)});
    const auto seqs = parse(p, stream, 1 + bit % 40);
    ASSERT_EQ(seqs, (std::vector<std::uint16_t>{2, 3})) << "bit " << bit;
  }
}

TEST(BeltStreamParser, ImpossibleLengthIsSkippedQuickly) {
  Bytes fake = {kMagic0, kMagic1, 0x01, 0x01, 0x00, 0x00, 0xFF, 0xFF};  // 65535-byte payload
  StreamParser p;
  const auto seqs = parse(p, concat({fake, test::heartbeat_frame(5)}), 1);
  EXPECT_EQ(seqs, (std::vector<std::uint16_t>{5}));
  EXPECT_EQ(p.stats().length_errors, 1u);
}

TEST(BeltStreamParser, CorruptLengthDelaysOnlyUntilEnoughBytesOrIdle) {
  Bytes fake = {kMagic0, kMagic1, 0x01, 0x01, 0x00, 0x00, 0x00, 0x02};  // claims 512 bytes
  const Bytes stream = concat({fake, test::heartbeat_frame(1)});
  StreamParser p;
  EXPECT_TRUE(parse(p, stream, 5, false).empty());  // waiting: could still be a 512-byte frame
  std::span<const std::uint8_t> f;
  ASSERT_TRUE(p.flush(f));  // the link went idle: the candidate is abandoned
  Message m;
  ASSERT_TRUE(decode(f, m).ok());
  EXPECT_EQ(m.seq, 1);
  EXPECT_FALSE(p.flush(f));
  // Without idle: enough further frames also push the false candidate out.
  StreamParser q;
  Bytes more = fake;
  for (std::uint16_t i = 1; i <= 40; ++i) more = concat({more, test::heartbeat_frame(i)});
  EXPECT_EQ(parse(q, more, 64, false).size(), 40u);
}

TEST(BeltStreamParser, RandomNoiseNeverYieldsAFrameAndRecovers) {
  std::mt19937 rng(11);
  Bytes noise(20000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  StreamParser p;
  EXPECT_TRUE(parse(p, noise, 333).empty());
  EXPECT_EQ(parse(p, concat({test::heartbeat_frame(9), test::heartbeat_frame(10)}), 4).size(), 2u);
}

TEST(BeltStreamParser, ResetDropsPartialFrame) {
  const Bytes f = test::heartbeat_frame(1);
  StreamParser p;
  EXPECT_TRUE(parse(p, Bytes(f.begin(), f.begin() + 10), 100).empty());
  p.reset();
  EXPECT_TRUE(parse(p, Bytes(f.begin() + 10, f.end()), 100).empty());
  EXPECT_EQ(parse(p, f, 100), (std::vector<std::uint16_t>{1}));
}

}  // namespace
}  // namespace sov::belt

// USB bulk framing: one frame per transfer, short-packet / ZLP termination at packet-size boundaries.
#include <gtest/gtest.h>

#include "sov/belt/crc16.hpp"
#include "sov/belt/usb.hpp"
#include "test_util.hpp"

namespace sov::belt {
namespace {

using test::Bytes;

std::vector<Bytes> packets(const Bytes& frame, std::size_t mps) {
  std::vector<Bytes> out;
  UsbPacketizer p(frame, mps);
  std::span<const std::uint8_t> pkt;
  while (p.next(pkt)) out.emplace_back(pkt.begin(), pkt.end());
  return out;
}

// A scene whose frame is exactly n bytes long (n = 27 + 16 k).
Bytes scene_of_size(std::size_t n) {
  SceneFrame s;
  s.object_count = static_cast<std::uint8_t>((n - scene_frame_size(0)) / kObjectSize);
  const Bytes f = test::encode_vec(1, s);
  EXPECT_EQ(f.size(), n);
  return f;
}

TEST(BeltUsb, PacketBoundaries) {
  // 27 + 16k lands on 64-byte multiples for no k; so test the packetizer on sliced frames too.
  for (const std::size_t mps : {kUsbFullSpeedMps, kUsbHighSpeedMps}) {
    for (const std::size_t n : {std::size_t{1}, mps - 1, mps, mps + 1, 2 * mps, kMaxMessageSizeV1}) {
      const Bytes frame(n, 0x5A);
      const auto pk = packets(frame, mps);
      EXPECT_EQ(pk.size(), usb_packet_count(n, mps)) << n;
      EXPECT_EQ(pk.back().empty(), usb_needs_zlp(n, mps)) << n;
      for (std::size_t i = 0; i + 1 < pk.size(); ++i) EXPECT_EQ(pk[i].size(), mps);
      EXPECT_LT(pk.back().size(), mps);
    }
  }
  EXPECT_EQ(packets({}, 64).size(), 1u);  // an empty transfer is a lone ZLP
}

TEST(BeltUsb, AssemblesFramesAtAndAroundBoundaries) {
  // 27 + 16 * 23 = 395; frames that straddle: 59 (< 64), 75 (> 64), 507 (< 512), 523 (> 512).
  for (const std::size_t mps : {kUsbFullSpeedMps, kUsbHighSpeedMps}) {
    UsbBulkAssembler a(mps);
    for (const std::size_t n : {std::size_t{27}, std::size_t{59}, std::size_t{75}, std::size_t{507},
                                std::size_t{523}, kMaxMessageSizeV1}) {
      const Bytes f = scene_of_size(n);
      int got = 0;
      for (const Bytes& p : packets(f, mps)) {
        if (a.push(p) == UsbBulkAssembler::Event::kFrame) {
          ++got;
          EXPECT_EQ(Bytes(a.frame().begin(), a.frame().end()), f);
        }
      }
      EXPECT_EQ(got, 1) << n;
    }
  }
}

TEST(BeltUsb, ExactMultipleNeedsZlp) {
  // A 64-byte frame: a heartbeat-sized header plus padding is not a valid message, so craft an
  // unknown-type frame of exactly 64 bytes; the assembler only checks framing.
  Bytes f(64, 0);
  f[0] = kMagic0, f[1] = kMagic1, f[2] = kVersion, f[3] = 0x70, f[6] = 54;
  Bytes body(f.begin(), f.end() - 2);
  const std::uint16_t c = crc16(body);
  f[62] = static_cast<std::uint8_t>(c), f[63] = static_cast<std::uint8_t>(c >> 8);
  UsbBulkAssembler a(64);
  EXPECT_EQ(a.push(f), UsbBulkAssembler::Event::kNone);    // full packet: could continue
  EXPECT_EQ(a.push({}), UsbBulkAssembler::Event::kFrame);  // the ZLP ends it
  EXPECT_EQ(a.frame().size(), 64u);
  Message m;
  EXPECT_EQ(decode(a.frame(), m).error, Error::kUnknownType);
}

TEST(BeltUsb, BadTransfersAreRejectedAndNextOneWorks) {
  UsbBulkAssembler a(64);
  const Bytes hb = test::heartbeat_frame(3);
  Bytes bad = hb;
  bad[10] ^= 0x04;
  EXPECT_EQ(a.push(bad), UsbBulkAssembler::Event::kError);
  Bytes two = hb;  // two frames in one transfer are not allowed
  two.insert(two.end(), hb.begin(), hb.end());
  EXPECT_EQ(a.push(two), UsbBulkAssembler::Event::kError);
  EXPECT_EQ(a.push(Bytes(65, 1)), UsbBulkAssembler::Event::kError);  // longer than wMaxPacketSize
  EXPECT_EQ(a.push({}), UsbBulkAssembler::Event::kNone);             // stray ZLP
  EXPECT_EQ(a.push(hb), UsbBulkAssembler::Event::kFrame);
  EXPECT_EQ(a.stats().frame_errors, 2u);
  EXPECT_EQ(a.stats().packet_errors, 1u);
}

TEST(BeltUsb, OverlongTransferOverflows) {
  UsbBulkAssembler a(64);
  const Bytes full(64, 0x53);
  for (std::size_t i = 0; i < kMaxFrameSize / 64 + 2; ++i)
    EXPECT_EQ(a.push(full), UsbBulkAssembler::Event::kNone);
  EXPECT_EQ(a.push(Bytes(3, 1)), UsbBulkAssembler::Event::kError);
  EXPECT_EQ(a.stats().overflows, 1u);
  EXPECT_EQ(a.push(test::heartbeat_frame(1)), UsbBulkAssembler::Event::kFrame);
}

}  // namespace
}  // namespace sov::belt

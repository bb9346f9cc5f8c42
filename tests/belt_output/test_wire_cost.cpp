#include <gtest/gtest.h>

#include "sov/belt/protocol.hpp"
#include "sov/belt_output/wire_cost.h"

namespace sov::belt_output {
namespace {

// The figures of docs/belt-protocol.md section 8.
TEST(WireCost, CanFrameBitsAsTheSpecTabulates) {
  EXPECT_EQ(can_frame_bits(8), 135u);
  EXPECT_EQ(can_frame_bits(5), 105u);
  EXPECT_EQ(can_frame_bits(4), 95u);
  EXPECT_EQ(can_frame_bits(3), 85u);
}

TEST(WireCost, FullSceneHeartbeatStatusConfigAndAck) {
  const WireCost full = wire_cost(belt::scene_frame_size(belt::kMaxObjects));
  EXPECT_EQ(full.frame_bytes, 539u);
  EXPECT_EQ(full.serial_bytes, 543u);
  EXPECT_EQ(full.can_frames, 77u);
  EXPECT_EQ(full.can_bits, 10395u);
  EXPECT_EQ(full.usb_fs_packets, 9u);
  EXPECT_EQ(wire_cost(belt::kFrameOverhead + belt::kHeartbeatSize).can_bits, 365u);
  EXPECT_EQ(wire_cost(belt::kFrameOverhead + belt::kBeltStatusSize).can_bits, 770u);
  EXPECT_EQ(wire_cost(belt::kFrameOverhead + belt::kConfigSize).can_bits, 375u);
  EXPECT_EQ(wire_cost(belt::kFrameOverhead + belt::kAckSize).can_bits, 355u);
  const WireCost eight = wire_cost(belt::scene_frame_size(8));
  EXPECT_EQ(eight.frame_bytes, 155u);
  EXPECT_EQ(eight.can_frames, 23u);
  EXPECT_EQ(eight.can_bits, 3045u);
}

TEST(WireCost, UsbAddsAZeroLengthPacketAfterAMultipleOfThePacketSize) {
  EXPECT_EQ(wire_cost(64).usb_fs_packets, 2u);
  EXPECT_EQ(wire_cost(65).usb_fs_packets, 2u);
  EXPECT_EQ(wire_cost(17).usb_fs_packets, 1u);
}

}  // namespace
}  // namespace sov::belt_output

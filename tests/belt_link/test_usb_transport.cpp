// The USB transport's state machine against a fake USB layer: enumeration failures, IN timeouts,
// OUT timeouts, stalls (clear halt), unplug / replug (hotplug and backoff), garbage and short
// transfers, the ZLP rule.
#include <gtest/gtest.h>

#include "fake_usb_device.hpp"
#include "link_test_util.hpp"
#include "sov/belt_link/status.h"
#include "sov/belt_link/usb_transport.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::test::Bytes;
using belt::test::heartbeat_frame;
using test::FakeUsbDevice;
using test::FakeUsbState;
using test::receive_within;
using test::status_frame;

class UsbTransportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.backoff_min = 100ms;
    cfg_.max_consecutive_errors = 3;
  }
  std::unique_ptr<UsbTransport> make() {
    return std::make_unique<UsbTransport>(std::make_unique<FakeUsbDevice>(dev_), "usb:1d6b:0104", cfg_);
  }
  FakeUsbState dev_;
  TransportConfig cfg_;
  Clock::time_point t0_ = Clock::time_point{} + 100s;
};

TEST_F(UsbTransportTest, OneFramePerTransferBothWays) {
  auto t = make();
  t->service(t0_);
  ASSERT_EQ(t->state(), LinkState::kUp);
  ASSERT_TRUE(t->send(heartbeat_frame(1), t0_).ok());
  ASSERT_EQ(dev_.out.size(), 1u);  // 17 bytes: one short packet ends the transfer, no ZLP
  EXPECT_EQ(dev_.out[0], heartbeat_frame(1));
  EXPECT_EQ(t->counters().bytes_sent, 17u);

  dev_.in.push_back({UsbStatus::kOk, status_frame(1)});
  dev_.in.push_back({UsbStatus::kOk, status_frame(2)});
  t->service(t0_);
  EXPECT_EQ(t->receive(), status_frame(1));
  EXPECT_EQ(t->receive(), status_frame(2));
  EXPECT_EQ(t->state(), LinkState::kUp);
}

TEST_F(UsbTransportTest, FrameOfAWholeNumberOfPacketsEndsWithAZlp) {
  dev_.mps = 8;  // a full-speed bulk endpoint may have 8-byte packets
  auto t = make();
  t->service(t0_);
  belt::Ack ack;
  ack.acked_type = 3;
  const Bytes frame = belt::test::encode_vec(1, ack);
  ASSERT_EQ(frame.size(), 16u);
  ASSERT_TRUE(t->send(frame, t0_).ok());
  ASSERT_EQ(dev_.out.size(), 2u);
  EXPECT_EQ(dev_.out[0], frame);
  EXPECT_TRUE(dev_.out[1].empty());
  EXPECT_EQ(t->usb_counters().zlps_sent, 1u);
}

TEST_F(UsbTransportTest, EnumerationFailureBacksOffAndRetries) {
  dev_.plugged = false;
  auto t = make();
  t->service(t0_);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->last_error(), "no belt on USB");
  dev_.plugged = true;
  dev_.open_failures_left = 1;  // found, but claiming fails once
  t->service(t->retry_at());
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_NE(t->last_error().find("BUSY"), std::string::npos);
  t->service(t->retry_at());
  EXPECT_EQ(t->state(), LinkState::kUp);
  EXPECT_EQ(t->counters().open_failures, 2u);
  EXPECT_EQ(t->counters().opens, 1u);
}

TEST_F(UsbTransportTest, InTimeoutIsNoDataAndNoError) {
  auto t = make();
  for (int i = 0; i < 10; ++i) t->service(t0_);
  EXPECT_EQ(t->state(), LinkState::kUp);
  EXPECT_FALSE(t->receive().has_value());
  EXPECT_EQ(t->counters().rx_bad_frames, 0u);
}

TEST_F(UsbTransportTest, GarbageShortAndOverlongTransfersAreCountedAndSkipped) {
  auto t = make();
  t->service(t0_);
  const Bytes garbage = {0xde, 0xad, 0xbe, 0xef, 0x00};
  Bytes truncated = status_frame(1);
  truncated.resize(20);
  Bytes two = status_frame(2);
  const Bytes second = status_frame(3);
  two.insert(two.end(), second.begin(), second.end());  // two frames in one transfer: not allowed
  Bytes corrupted = status_frame(4);
  corrupted[12] ^= 0x01;
  const Bytes overlong(2000, 0x55);
  dev_.in.push_back({UsbStatus::kOk, garbage});
  dev_.in.push_back({UsbStatus::kOk, {}});  // a stray ZLP
  dev_.in.push_back({UsbStatus::kOk, truncated});
  dev_.in.push_back({UsbStatus::kOk, two});
  dev_.in.push_back({UsbStatus::kOk, corrupted});
  dev_.in.push_back({UsbStatus::kOk, overlong});  // the fake reports kOverflow
  dev_.in.push_back({UsbStatus::kOk, status_frame(5)});
  t->service(t0_);
  EXPECT_EQ(t->receive(), status_frame(5));
  EXPECT_FALSE(t->receive().has_value());
  const TransportCounters& c = t->counters();
  EXPECT_EQ(c.rx_bad_frames, 5u);
  const std::size_t in_buffer = 1088;  // 1034 rounded up to 64-byte packets: what one IN read holds
  EXPECT_EQ(c.rx_discarded_bytes,
            garbage.size() + truncated.size() + two.size() + corrupted.size() + in_buffer);
  EXPECT_EQ(t->usb_counters().stray_zlps, 1u);
  EXPECT_EQ(t->state(), LinkState::kUp);
}

TEST_F(UsbTransportTest, DataCutOffByAnInTimeoutIsDiscarded) {
  auto t = make();
  t->service(t0_);
  Bytes part = status_frame(1);
  part.resize(16);
  dev_.in.push_back({UsbStatus::kTimeout, part});
  dev_.in.push_back({UsbStatus::kOk, status_frame(2)});
  EXPECT_EQ(receive_within(*t), status_frame(2));
  EXPECT_EQ(t->counters().rx_bad_frames, 1u);
}

TEST_F(UsbTransportTest, StalledEndpointsAreCleared) {
  auto t = make();
  t->service(t0_);
  dev_.in.push_back({UsbStatus::kStall, {}});
  t->service(t0_);
  EXPECT_EQ(dev_.in_halts_cleared, 1);
  dev_.out_results.push_back({UsbStatus::kStall, 0});
  EXPECT_EQ(t->send(heartbeat_frame(1), t0_).error().code, ErrorCode::kIo);
  EXPECT_EQ(dev_.out_halts_cleared, 1);
  EXPECT_EQ(t->usb_counters().stalls_cleared, 2u);
  EXPECT_EQ(t->state(), LinkState::kUp);  // two failures in a row, the limit is three
  ASSERT_TRUE(t->send(heartbeat_frame(2), t0_).ok());
  EXPECT_EQ(dev_.out.back(), heartbeat_frame(2));
}

TEST_F(UsbTransportTest, OutTimeoutsAreCountedAndAPartialTransferIsEndedWithAZlp) {
  auto t = make();
  t->service(t0_);
  std::mt19937 rng(7);
  const Bytes scene = belt::test::encode_vec(1, belt::test::random_scene(rng, 10));
  dev_.out_results.push_back({UsbStatus::kTimeout, 128});  // two packets went out, then the belt stopped
  EXPECT_EQ(t->send(scene, t0_).error().code, ErrorCode::kTimeout);
  EXPECT_EQ(t->counters().send_timeouts, 1u);
  ASSERT_TRUE(t->send(heartbeat_frame(3), t0_).ok());
  ASSERT_EQ(dev_.out.size(), 2u);
  EXPECT_TRUE(dev_.out[0].empty()) << "the cut transfer is ended before the next frame";
  EXPECT_EQ(dev_.out[1], heartbeat_frame(3));
}

TEST_F(UsbTransportTest, RepeatedOutTimeoutsDropTheLink) {
  auto t = make();
  t->service(t0_);
  for (int i = 0; i < 3; ++i) dev_.out_results.push_back({UsbStatus::kTimeout, 0});
  for (int i = 0; i < 3; ++i) (void)t->send(heartbeat_frame(1), t0_);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->counters().send_timeouts, 3u);
  EXPECT_EQ(t->counters().link_losses, 1u);
  EXPECT_EQ(dev_.closes, 1);
}

TEST_F(UsbTransportTest, UnplugDropsTheLinkAndReplugReenumerates) {
  auto t = make();
  t->service(t0_);
  dev_.plugged = false;
  t->service(t0_ + 1ms);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->counters().link_losses, 1u);
  t->service(t->retry_at());  // still unplugged
  EXPECT_EQ(t->state(), LinkState::kBackoff);

  dev_.plugged = true;  // no hotplug event: found again when the backoff ends
  t->service(t->retry_at());
  EXPECT_EQ(t->state(), LinkState::kUp);
  EXPECT_EQ(t->counters().opens, 2u);

  dev_.plugged = false;
  EXPECT_EQ(t->send(heartbeat_frame(1), t0_ + 2s).error().code, ErrorCode::kIo);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  dev_.plugged = true;
  dev_.arrived = true;         // hotplug: re-enumerate at once
  t->service(t0_ + 2s + 1ms);  // long before the backoff ends
  EXPECT_EQ(t->state(), LinkState::kUp);
  EXPECT_EQ(t->counters().opens, 3u);
  dev_.in.push_back({UsbStatus::kOk, status_frame(9)});
  EXPECT_EQ(receive_within(*t), status_frame(9));
  EXPECT_NE(format_status(*t).find("usb:1d6b:0104 state=up"), std::string::npos);
}

}  // namespace
}  // namespace sov::belt_link

#include <gtest/gtest.h>

#include <array>

#include "sov/belt_output/belt_log.h"

namespace sov::belt_output {
namespace {

TEST(BeltLog, SceneLineCarriesCaptureTimeBytesObjectsAndAlerts) {
  const std::array<std::uint8_t, 3> bytes = {0x53, 0x56, 0x0A};
  SentFrame f;
  f.sent = Clock::time_point(std::chrono::nanoseconds(1'000'050'000));
  f.capture = Clock::time_point(std::chrono::nanoseconds(1'000'000'000));
  f.type = belt::MsgType::kScene;
  f.seq = 7;
  f.bytes = bytes;
  f.object_count = 2;
  f.alerts = belt::kAlertDropAhead | belt::kAlertPathBlocked;
  EXPECT_EQ(
      belt_log_line(f),
      "{\"t\": 1000000000, \"sent\": 1000050000, \"seq\": 7, \"type\": \"scene\", \"bytes\": \"53560a\", "
      "\"objects\": 2, \"alerts\": [\"drop_ahead\", \"path_blocked\"]}");
}

TEST(BeltLog, HeartbeatLineUsesTheSendTime) {
  const std::array<std::uint8_t, 1> bytes = {0xFF};
  SentFrame f;
  f.sent = Clock::time_point(std::chrono::nanoseconds(42));
  f.type = belt::MsgType::kHeartbeat;
  f.bytes = bytes;
  EXPECT_EQ(belt_log_line(f),
            "{\"t\": 42, \"sent\": 42, \"seq\": 0, \"type\": \"heartbeat\", \"bytes\": \"ff\"}");
}

TEST(BeltLog, AlertNamesInBitOrder) {
  EXPECT_EQ(alerts_json(0), "[]");
  EXPECT_EQ(alerts_json(0x3F),
            "[\"drop_ahead\", \"head_height\", \"approaching\", \"path_blocked\", "
            "\"sensor_degraded\", \"host_battery_low\"]");
}

}  // namespace
}  // namespace sov::belt_output

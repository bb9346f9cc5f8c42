// The host's serial backend (drivers/belt, make_transport("serial:...")) against sov-belt-sim over a
// real pseudo-terminal: the two ends of the belt link, written separately, agree on the wire.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>

#include "child_process.hpp"
#include "sim_log.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt_link/factory.h"

namespace sov::belt {
namespace {

using Clock = std::chrono::steady_clock;
using test::json;
using namespace std::chrono_literals;

TEST(BeltSimWithSerialTransport, TheHostBackendDrivesTheSimulatedBelt) {
  test::ChildProcess child({std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--pty", "--exit-after-ms", "60000"});
  ASSERT_TRUE(child.started());
  const std::optional<std::string> first = child.read_line(Clock::now() + 10s);
  ASSERT_TRUE(first.has_value() && first->rfind("pty ", 0) == 0) << first.value_or("(nothing)");
  auto made = belt_link::make_transport("serial:" + first->substr(4));
  ASSERT_TRUE(made.ok()) << made.error().message;
  belt_link::Transport& link = **made;

  SceneFrame scene;
  scene.mode = Mode::kWalk;
  scene.object_count = 1;
  scene.objects[0].azimuth_cdeg = 6000;  // +60 deg
  scene.objects[0].distance_mm = 1500;
  Heartbeat hb;
  hb.state = HostState::kRunning;
  std::uint16_t seq = 1;
  Clock::time_point next_hb{}, next_scene{};
  std::optional<BeltStatus> status;
  auto send = [&link](const auto& body, std::uint16_t s, Clock::time_point now) {
    std::uint8_t frame[kMaxFrameSize];
    const Result<std::size_t> r = encode(s, body, frame);
    ASSERT_TRUE(r.ok());
    (void)link.send(std::span<const std::uint8_t>(frame, r.value), now);
  };
  test::SimLog log{child, [&] {
                     const Clock::time_point now = Clock::now();
                     link.service(now);
                     if (link.state() != belt_link::LinkState::kUp) return;
                     if (now >= next_hb) {
                       send(hb, seq, now);
                       next_hb = now + 200ms;
                     }
                     if (now >= next_scene) {
                       send(scene, seq++, now);
                       next_scene = now + 66ms;
                     }
                     while (auto f = link.receive()) {
                       Message m;
                       if (decode(*f, m).ok() && m.type == MsgType::kBeltStatus) status = m.status;
                     }
                   }};
  const auto right = log.wait_for(
      10s, [](const json& j) { return test::is_actuators(j, "up") && j.value("active", 0) > 0; });
  ASSERT_TRUE(right.has_value()) << "the belt never rendered what the serial transport sent";
  EXPECT_TRUE(test::drives_only_side(*right, +1)) << right->dump();
  (void)log.wait_for(3s, [&status](const json&) { return status.has_value(); });
  ASSERT_TRUE(status.has_value()) << "the transport delivered no BeltStatus";
  EXPECT_EQ(status->actuator_count, 8);
  EXPECT_TRUE(status->flags & kBeltLinkOk);
  EXPECT_EQ(link.counters().rx_bad_frames, 0u);

  child.signal(SIGTERM);
  const auto exit_line = log.wait_for(5s, [](const json& j) { return j.value("event", "") == "exit"; });
  ASSERT_TRUE(exit_line.has_value());
  EXPECT_EQ(exit_line->value("rx_crc_errors", -1), 0);
  EXPECT_EQ(exit_line->value("rx_framing_errors", -1), 0);
  EXPECT_EQ(child.wait_exit(5s), std::optional<int>(0));
}

}  // namespace
}  // namespace sov::belt

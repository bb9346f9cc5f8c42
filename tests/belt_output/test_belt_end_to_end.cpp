// The whole belt path over a real pseudo-terminal: scene frames -> SceneEncoder -> BeltLink -> the
// serial transport (COBS, termios) -> sov-belt-sim running the belt's firmware core. The host is
// sov-belt-play, a separate process, so "stopping the host" is killing it (no orderly Stopping) and
// "restarting it" is a new process on the same belt, which keeps running throughout.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_log.hpp"
#include "sov/scene/scene_frame.h"
#include "test_support.h"

namespace sov::belt_output {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using test::json;
using namespace std::chrono_literals;

constexpr std::int64_t kLinkTimeoutMs = 500;  // the belt's default supervision (spec 3.3)
// "Stops scene rendering within 20 ms" (spec 6), plus 80 ms of host scheduling delay on a loaded
// machine, as tests/belt_sim allows (the exact 500 ms is asserted with an injected clock in
// tests/belt_firmware).
constexpr std::int64_t kReactMs = 20 + 80;

/// One second of a scene log at 15 Hz with one obstacle 1.5 m away at `azimuth_deg` (+ right).
void write_scene_log(const fs::path& file, double azimuth_deg) {
  std::ofstream out(file);
  const double a = azimuth_deg * std::numbers::pi / 180.0;
  for (int i = 0; i < 15; ++i) {
    scene::SceneFrame f;
    f.t = 1'000'000'000LL + i * 1'000'000'000LL / 15;
    f.frame = i;
    f.free_space = scene::FreeSpace{0.0, 4.0, 1.2};
    scene::SceneObject o;
    o.id = 3;
    o.center[0] = 1.5 * std::sin(a);
    o.center[2] = 1.5 * std::cos(a);
    o.size[0] = 0.4;
    o.size[1] = 1.0;
    o.size[2] = 0.4;
    o.distance_m = 1.5;
    o.azimuth_deg = azimuth_deg;
    f.objects.push_back(o);
    out << scene::to_json_line(f) << '\n';
  }
}

bool rendering(const json& j) {
  return test::is_actuators(j, "up") && j.value("active", 0) > 0;
}

/// Whether the object cues drive only one side of the default 8-actuator ring (actuator i at
/// i * 45 deg): +1 right, -1 left. The free-direction cue (straight ahead here) is not an object cue.
bool drives_only_side(const json& j, int side) {
  const std::vector<int> intensity = j.at("intensity").get<std::vector<int>>();
  const std::vector<std::string> pattern = j.at("pattern").get<std::vector<std::string>>();
  bool any = false;
  for (std::size_t i = 0; i < intensity.size(); ++i) {
    if (intensity[i] == 0 || pattern[i] == "free_direction") continue;
    const int az = static_cast<int>(i) * 45;
    const int s = az == 0 || az == 180 ? 0 : (az < 180 ? 1 : -1);
    if (s != side) return false;
    any = true;
  }
  return any;
}

std::vector<std::string> host_argv(const fs::path& scenes, const std::string& pty) {
  return {std::string(SOV_BIN_DIR) + "/sov-belt-play", scenes.string(), "--belt", "serial:" + pty, "--loop"};
}

TEST(BeltEndToEnd, RightThenLeftOverAPtyWithLinkLostWhenTheHostDiesAndRecoveryWithoutABeltRestart) {
  test::TempDir tmp;
  write_scene_log(tmp / "right.jsonl", 60.0);
  write_scene_log(tmp / "left.jsonl", -60.0);
  test::ChildProcess belt(
      {std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--pty", "--actuators", "8", "--exit-after-ms", "60000"});
  ASSERT_TRUE(belt.started());
  const std::optional<std::string> first = belt.read_line(Clock::now() + 10s);
  ASSERT_TRUE(first.has_value()) << "no first line from sov-belt-sim";
  ASSERT_EQ(first->rfind("pty /dev/", 0), 0u) << *first;
  const std::string pty = first->substr(4);
  test::SimLog log{belt, {}};

  {
    test::ChildProcess host(host_argv(tmp / "right.jsonl", pty));
    ASSERT_TRUE(host.started());
    const auto right = log.wait_for(10s, rendering);
    ASSERT_TRUE(right.has_value()) << "the belt never rendered the host's scene";
    EXPECT_TRUE(drives_only_side(*right, +1)) << right->dump();
    // The scenes keep coming at the link's rate (about 15 a second), and nothing moves sides.
    int scenes = 0;
    const auto flowing = log.wait_for(5s, [&](const json& j) {
      if (rendering(j)) {
        EXPECT_TRUE(drives_only_side(j, +1)) << j.dump();
      }
      scenes += j.value("event", "") == "rx" && j.value("type", "") == "scene" ? 1 : 0;
      return scenes >= 10;
    });
    ASSERT_TRUE(flowing.has_value()) << "scenes stopped coming";
    host.signal(SIGKILL);  // the host dies: no Stopping heartbeat
    ASSERT_TRUE(host.wait_exit(5s).has_value());
  }
  const auto lost = log.wait_for(3s, [](const json& j) { return test::is_actuators(j, "lost"); });
  ASSERT_TRUE(lost.has_value()) << "no link-lost pattern after the host died";
  ASSERT_GE(log.last_rx_ms, 0);
  const std::int64_t silence_ms = lost->value("t_ms", 0) - log.last_rx_ms;
  RecordProperty("link_lost_after_last_frame_ms", static_cast<int>(silence_ms));
  EXPECT_GE(silence_ms, kLinkTimeoutMs);
  EXPECT_LE(silence_ms, kLinkTimeoutMs + kReactMs) << "link lost later than 500 ms after the last frame";
  for (const std::string& p : lost->at("pattern").get<std::vector<std::string>>()) EXPECT_EQ(p, "link_lost");

  // A new host process on the same, still running belt: normal patterns again, now on the left.
  test::ChildProcess host(host_argv(tmp / "left.jsonl", pty));
  ASSERT_TRUE(host.started());
  const auto left = log.wait_for(10s, rendering);
  ASSERT_TRUE(left.has_value()) << "the belt did not come back with the restarted host";
  EXPECT_TRUE(drives_only_side(*left, -1)) << left->dump();
  host.signal(SIGTERM);  // in order: a Stopping heartbeat silences the belt at once
  EXPECT_EQ(host.wait_exit(5s), std::optional<int>(0));
  const auto stopped = log.wait_for(3s, [](const json& j) { return test::is_actuators(j, "stopped"); });
  EXPECT_TRUE(stopped.has_value()) << "no orderly stop after SIGTERM";

  belt.signal(SIGTERM);
  const auto exit_line = log.wait_for(5s, [](const json& j) { return j.value("event", "") == "exit"; });
  ASSERT_TRUE(exit_line.has_value());
  EXPECT_EQ(exit_line->value("link_losses", 0), 1) << "one loss: the killed host; the belt never restarted";
  EXPECT_EQ(belt.wait_exit(5s), std::optional<int>(0));
}

TEST(BeltEndToEnd, SovdReplayDrivesTheBeltLiveFromARecording) {
  test::TempDir tmp;
  test::write_small_recording(tmp / "rec", 8, 96, 64);  // 0.5 s at 15 Hz
  test::ChildProcess belt(
      {std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--pty", "--actuators", "8", "--exit-after-ms", "60000"});
  ASSERT_TRUE(belt.started());
  const std::optional<std::string> first = belt.read_line(Clock::now() + 10s);
  ASSERT_TRUE(first.has_value() && first->rfind("pty /dev/", 0) == 0) << first.value_or("no first line");
  const std::string pty = first->substr(4);
  const auto r = test::run_command(
      std::string(SOV_BIN_DIR) + "/sovd replay " + (tmp / "rec").string() + " --belt serial:" + pty,
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The link came up, the belt answered (BeltStatus, the Config's Ack), and every scene was offered.
  EXPECT_THAT(r.err, ::testing::HasSubstr("state=up"));
  EXPECT_THAT(r.err, ::testing::HasSubstr("scenes_submitted=8 "));
  EXPECT_THAT(r.err, ::testing::HasSubstr("acks_received=1 "));
  EXPECT_THAT(r.err, ::testing::Not(::testing::HasSubstr("statuses_received=0 ")));
  EXPECT_THAT(r.err, ::testing::HasSubstr("belt fw="));
  test::SimLog log{belt, {}};
  // Everything sovd sent is already in the belt's log: its last word was the Stopping heartbeat.
  const auto stopped = log.wait_for(3s, [](const json& j) { return test::is_actuators(j, "stopped"); });
  ASSERT_TRUE(stopped.has_value()) << "sovd's Stopping heartbeat did not silence the belt";
  belt.signal(SIGTERM);
  const auto exit_line = log.wait_for(5s, [](const json& j) { return j.value("event", "") == "exit"; });
  ASSERT_TRUE(exit_line.has_value());
  EXPECT_GE(exit_line->value("heartbeats", 0), 2);
  EXPECT_EQ(exit_line->value("rx_crc_errors", -1), 0);
  EXPECT_EQ(exit_line->value("rx_framing_errors", -1), 0);
  EXPECT_EQ(exit_line->value("link_losses", -1), 0) << "an orderly stop is not a link loss";
}

}  // namespace
}  // namespace sov::belt_output

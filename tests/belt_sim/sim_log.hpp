#pragma once
// Following sov-belt-sim's JSON-lines log (docs/belt-protocol.md 10.5) against deadlines, while the
// test's host side keeps to its own schedule.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace sov::test {

using json = nlohmann::json;

struct SimLog {
  ChildProcess& child;
  std::function<void()> tick;    // the host's work between lines: send what is due, drain replies
  std::int64_t last_rx_ms = -1;  // t_ms of the last message the belt accepted
  int scenes_accepted = 0;
  int acks_sent = 0;

  /// Reads lines until `pred` holds for one (returned) or the timeout passes.
  std::optional<json> wait_for(std::chrono::steady_clock::duration timeout,
                               const std::function<bool(const json&)>& pred) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (tick) tick();
      const std::optional<std::string> line =
          child.read_line(std::min(deadline, Clock::now() + std::chrono::milliseconds(10)));
      if (!line) continue;
      json j = json::parse(*line, nullptr, false);
      if (j.is_discarded()) continue;
      if (j.value("event", "") == "rx" && j.value("outcome", "") == "accepted") {
        last_rx_ms = j.value("t_ms", 0);
        scenes_accepted += j.value("type", "") == "scene" ? 1 : 0;
      }
      if (j.value("event", "") == "tx" && j.value("type", "") == "ack") ++acks_sent;
      if (pred(j)) return j;
    }
    return std::nullopt;
  }
};

inline bool is_actuators(const json& j, const char* link) {
  return j.value("event", "") == "actuators" && j.value("link", "") == link;
}

/// Sides driven, on the default 8-actuator ring (actuator i at i * 45 deg): +1 right, -1 left.
inline bool drives_only_side(const json& j, int side) {
  const std::vector<int> intensity = j.at("intensity").get<std::vector<int>>();
  bool any = false;
  for (std::size_t i = 0; i < intensity.size(); ++i) {
    if (intensity[i] == 0) continue;
    const int az = static_cast<int>(i) * 45;
    const int s = az == 0 || az == 180 ? 0 : (az < 180 ? 1 : -1);
    if (s != side) return false;
    any = true;
  }
  return any;
}

}  // namespace sov::test

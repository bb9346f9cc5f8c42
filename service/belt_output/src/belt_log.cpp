#include "sov/belt_output/belt_log.h"

#include <array>
#include <chrono>

namespace sov::belt_output {
namespace {

std::int64_t ns_of(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

std::string hex(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    s.push_back(kDigits[b >> 4]);
    s.push_back(kDigits[b & 0x0F]);
  }
  return s;
}

}  // namespace

std::string alerts_json(std::uint8_t alerts) {
  static constexpr std::array<const char*, 6> kNames = {
      "drop_ahead", "head_height", "approaching", "path_blocked", "sensor_degraded", "host_battery_low"};
  std::string s = "[";
  for (std::size_t bit = 0; bit < kNames.size(); ++bit) {
    if (!(alerts & (1u << bit))) continue;
    if (s.size() > 1) s += ", ";
    s += '"';
    s += kNames[bit];
    s += '"';
  }
  return s + "]";
}

std::string belt_log_line(const SentFrame& f) {
  std::string s = "{\"t\": " + std::to_string(ns_of(f.capture.value_or(f.sent)));
  s += ", \"sent\": " + std::to_string(ns_of(f.sent));
  s += ", \"seq\": " + std::to_string(f.seq);
  s += ", \"type\": \"" + std::string(to_string(f.type)) + "\"";
  s += ", \"bytes\": \"" + hex(f.bytes) + "\"";
  if (f.type == belt::MsgType::kScene) {
    s += ", \"objects\": " + std::to_string(f.object_count);
    s += ", \"alerts\": " + alerts_json(f.alerts);
  }
  return s + "}";
}

}  // namespace sov::belt_output

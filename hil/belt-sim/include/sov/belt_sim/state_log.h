#pragma once
// \brief sov-belt-sim's log: one JSON object a line, flushed at once so a test can follow it
// (docs/belt-protocol.md, 10.5, lists the events and their fields).

#include <cstdint>
#include <cstdio>
#include <string>

#include "sov/belt_fw/firmware.hpp"

namespace sov::belt_sim {

class StateLog {
 public:
  /// \param out an open stream; not closed here.
  explicit StateLog(std::FILE* out) : out_(out) {}

  void start(std::uint32_t t_ms, const std::string& port, const belt::fw::ActuatorLayout& layout);
  void actuators(std::uint32_t t_ms, belt::fw::LinkPhase link, const belt::fw::ActuatorFrame& f);
  void rx(std::uint32_t t_ms, const belt::fw::RxEvent& e);
  void tx(std::uint32_t t_ms, std::uint8_t type, std::uint16_t seq);
  /// \brief `event` is "counters" (an error counter changed) or "exit".
  void counters(std::uint32_t t_ms, const char* event, const belt::fw::FirmwareCounters& c,
                std::uint64_t tx_dropped);
  void error(std::uint32_t t_ms, const std::string& message);

 private:
  void line(const std::string& s);
  std::FILE* out_;
};

/// \brief "scene", "heartbeat", "config", "status", "ack", or "0xNN" for a type v1 does not define.
std::string type_name(std::uint8_t type);

}  // namespace sov::belt_sim

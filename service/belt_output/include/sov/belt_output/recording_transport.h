#pragma once
// \brief A belt transport with no belt behind it: up from the first service(), it checks every frame
// it is given (magic, length, CRC) and hands it to a sink. `sovd replay --belt-log` drives BeltLink
// through it, so the log holds exactly what a real transport would have been asked to send.

#include <functional>

#include "sov/belt_link/transport.h"

namespace sov::belt_output {

class RecordingTransport final : public belt_link::Transport {
 public:
  using Sink = std::function<void(std::span<const std::uint8_t> frame, belt_link::Clock::time_point now)>;
  explicit RecordingTransport(Sink sink = {}) : sink_(std::move(sink)) {}

  [[nodiscard]] std::string describe() const override { return "record"; }
  void service(belt_link::Clock::time_point now) override;
  Status send(std::span<const std::uint8_t> frame, belt_link::Clock::time_point now) override;
  std::optional<std::vector<std::uint8_t>> receive() override { return std::nullopt; }
  [[nodiscard]] belt_link::LinkState state() const override { return state_; }
  [[nodiscard]] const belt_link::TransportCounters& counters() const override { return counters_; }

 private:
  Sink sink_;
  belt_link::LinkState state_ = belt_link::LinkState::kClosed;
  belt_link::TransportCounters counters_;
};

}  // namespace sov::belt_output

#pragma once
// \brief A belt transport with no belt behind it: up from the first service(), it checks every frame
// it is given (one whole frame: magic, length, CRC), counts it and keeps nothing; the belt never
// answers. `sovd replay --belt-log` and sov-bench-belt-output drive BeltLink through it and record what the
// link sent through BeltLink's sent-frame observer.

#include "sov/belt_link/transport.h"

namespace sov::belt_output {

class NullTransport final : public belt_link::Transport {
 public:
  [[nodiscard]] std::string describe() const override { return "null"; }
  void service(belt_link::Clock::time_point now) override;
  Status send(std::span<const std::uint8_t> frame, belt_link::Clock::time_point now) override;
  std::optional<std::vector<std::uint8_t>> receive() override { return std::nullopt; }
  [[nodiscard]] belt_link::LinkState state() const override { return state_; }
  [[nodiscard]] const belt_link::TransportCounters& counters() const override { return counters_; }

 private:
  belt_link::LinkState state_ = belt_link::LinkState::kClosed;
  belt_link::TransportCounters counters_;
};

}  // namespace sov::belt_output

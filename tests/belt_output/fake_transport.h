#pragma once
// A minimal in-memory belt transport for the BeltLink tests: up or down on request, records every
// frame sent, hands out queued belt frames, fails sends on request.

#include <deque>
#include <vector>

#include "sov/belt/protocol.hpp"
#include "sov/belt_link/transport.h"

namespace sov::belt_output::testing {

class FakeTransport final : public belt_link::Transport {
 public:
  struct Sent {
    belt_link::Clock::time_point at;
    std::vector<std::uint8_t> bytes;
    belt::Message message;
  };

  std::string describe() const override { return "fake"; }
  void service(belt_link::Clock::time_point) override {}
  Status send(std::span<const std::uint8_t> frame, belt_link::Clock::time_point now) override {
    if (state_ != belt_link::LinkState::kUp) {
      ++counters_.send_errors;
      return make_error(ErrorCode::kIo, "fake: down");
    }
    if (fail_sends) {
      ++counters_.send_timeouts;
      return make_error(ErrorCode::kTimeout, "fake: timeout");
    }
    Sent s{now, std::vector<std::uint8_t>(frame.begin(), frame.end()), {}};
    if (!belt::decode(frame, s.message).ok()) return make_error(ErrorCode::kInvalidInput, "fake: bad frame");
    ++counters_.frames_sent;
    counters_.bytes_sent += frame.size();
    sent.push_back(std::move(s));
    return {};
  }
  std::optional<std::vector<std::uint8_t>> receive() override {
    if (inbox.empty()) return std::nullopt;
    auto f = std::move(inbox.front());
    inbox.pop_front();
    return f;
  }
  belt_link::LinkState state() const override { return state_; }
  const belt_link::TransportCounters& counters() const override { return counters_; }

  void set_up(bool up) { state_ = up ? belt_link::LinkState::kUp : belt_link::LinkState::kBackoff; }
  template <typename Body>
  void queue_from_belt(std::uint16_t seq, const Body& body) {
    std::vector<std::uint8_t> buf(belt::kMaxFrameSize);
    auto n = belt::encode(seq, body, buf);
    buf.resize(n.value);
    inbox.push_back(std::move(buf));
  }
  /// The frames sent of one type.
  std::vector<const Sent*> of(belt::MsgType t) const {
    std::vector<const Sent*> v;
    for (const Sent& s : sent) {
      if (s.message.type == t) v.push_back(&s);
    }
    return v;
  }

  std::vector<Sent> sent;
  std::deque<std::vector<std::uint8_t>> inbox;
  bool fail_sends = false;

 private:
  belt_link::LinkState state_ = belt_link::LinkState::kUp;
  belt_link::TransportCounters counters_;
};

/// The BeltStatus of docs/belt-protocol.md 7.4: fw 1.2.772, 16 actuators from -180 deg every
/// 22.5 deg, actuators 0 and 2 faulted, 31.5 degC, 3900 mV, 80 %, link_ok, 1 CRC error, 2 rejected.
inline belt::BeltStatus spec_belt_status() {
  belt::BeltStatus st;
  st.fw_major = 1;
  st.fw_minor = 2;
  st.fw_patch = 772;
  st.actuator_count = 16;
  st.first_azimuth_cdeg = -18000;
  st.spacing_cdeg = 2250;
  st.motor_faults = 0x5;
  st.temperature_ddegc = 315;
  st.battery_mv = 3900;
  st.battery_percent = 80;
  st.flags = belt::kBeltLinkOk;
  st.rx_crc_errors = 1;
  st.rx_rejected = 2;
  return st;
}

}  // namespace sov::belt_output::testing

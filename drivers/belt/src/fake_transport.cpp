#include "sov/belt_link/fake_transport.h"

namespace sov::belt_link {

void FakeTransport::service(Clock::time_point now) {
  if (state_ == LinkState::kUp || (state_ == LinkState::kBackoff && now < retry_at_)) return;
  if (!available_) {
    ++counters_.open_failures;
    state_ = LinkState::kBackoff;
    retry_at_ = now + config_.backoff_min;
    return;
  }
  ++counters_.opens;
  state_ = LinkState::kUp;
}

Status FakeTransport::send(std::span<const std::uint8_t> frame, Clock::time_point now) {
  if (!is_one_frame(frame)) {
    return make_error(ErrorCode::kInvalidInput, "fake send: not one valid protocol frame");
  }
  if (state_ != LinkState::kUp) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kIo, "fake send: link not up");
  }
  if (failing_sends_ > 0) {
    --failing_sends_;
    if (fail_code_ == ErrorCode::kTimeout) {
      ++counters_.send_timeouts;
      return make_error(ErrorCode::kTimeout, "fake send: deadline passed");
    }
    ++counters_.send_errors;
    return make_error(fail_code_, "fake send: injected failure");
  }
  (void)now;
  sent_.emplace_back(frame.begin(), frame.end());
  ++counters_.frames_sent;
  counters_.bytes_sent += frame.size();
  return {};
}

std::optional<std::vector<std::uint8_t>> FakeTransport::receive() {
  return rx_.pop();
}

void FakeTransport::inject(std::span<const std::uint8_t> frame) {
  counters_.bytes_received += frame.size();
  if (!is_one_frame(frame)) {
    ++counters_.rx_bad_frames;
    counters_.rx_discarded_bytes += frame.size();
    return;
  }
  rx_.push(frame, counters_);
}

void FakeTransport::drop_link(Clock::time_point now) {
  if (state_ != LinkState::kUp) return;
  ++counters_.link_losses;
  state_ = LinkState::kBackoff;
  retry_at_ = now + config_.backoff_min;
}

void FakeTransport::fail_next_sends(std::uint32_t n, ErrorCode code) {
  failing_sends_ = n;
  fail_code_ = code;
}

}  // namespace sov::belt_link

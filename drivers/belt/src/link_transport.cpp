#include "sov/belt_link/link_transport.h"

#include <algorithm>

namespace sov::belt_link {

void LinkTransport::service(Clock::time_point now) {
  if (state_ == LinkState::kClosed ||
      (state_ == LinkState::kBackoff && (now >= retry_at_ || device_arrived()))) {
    try_open(now);
  }
  if (state_ != LinkState::kUp) return;
  switch (poll_link(now + config_.receive_timeout)) {
    case IoStatus::kOk:
    case IoStatus::kTimeout: break;  // nothing (more) to read is not a failure
    case IoStatus::kError: transfer_failed(now, "receive failed"); break;
    case IoStatus::kGone: lose_link(now, "device gone while receiving"); break;
  }
}

Status LinkTransport::send(std::span<const std::uint8_t> frame, Clock::time_point now) {
  if (!is_one_frame(frame)) {
    return make_error(ErrorCode::kInvalidInput, "belt send: not one valid protocol frame");
  }
  if (state_ != LinkState::kUp) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kIo, std::string("belt send: link ") + std::string(to_string(state_)));
  }
  switch (write_frame(frame, now + config_.send_timeout)) {
    case IoStatus::kOk:
      ++counters_.frames_sent;
      consecutive_errors_ = 0;
      return {};
    case IoStatus::kTimeout:
      ++counters_.send_timeouts;
      transfer_failed(now, "send timed out");
      return make_error(ErrorCode::kTimeout, "belt send: deadline passed");
    case IoStatus::kError:
      ++counters_.send_errors;
      transfer_failed(now, "send failed");
      return make_error(ErrorCode::kIo, "belt send: write failed");
    case IoStatus::kGone: break;
  }
  ++counters_.send_errors;
  lose_link(now, "device gone while sending");
  return make_error(ErrorCode::kIo, "belt send: device gone");
}

std::string LinkTransport::status_details() const {
  return last_error_.empty() ? std::string() : "last_error=" + last_error_;
}

std::optional<std::vector<std::uint8_t>> LinkTransport::receive() {
  return rx_.pop();
}

void LinkTransport::deliver(std::span<const std::uint8_t> frame) {
  rx_.push(frame, counters_);
}

void LinkTransport::try_open(Clock::time_point now) {
  state_ = LinkState::kOpening;
  const Status st = open_link();
  if (!st.ok()) {
    ++counters_.open_failures;
    close_link();
    back_off(now, st.error().message);
    return;
  }
  ++counters_.opens;
  state_ = LinkState::kUp;
  delay_ = config_.backoff_min;
  consecutive_errors_ = 0;
}

void LinkTransport::back_off(Clock::time_point now, std::string why) {
  state_ = LinkState::kBackoff;
  last_error_ = std::move(why);
  retry_at_ = now + delay_;
  delay_ = std::min(delay_ * 2, std::max(config_.backoff_max, config_.backoff_min));
}

void LinkTransport::lose_link(Clock::time_point now, std::string why) {
  close_link();
  ++counters_.link_losses;
  back_off(now, std::move(why));
}

void LinkTransport::transfer_failed(Clock::time_point now, const char* what) {
  if (++consecutive_errors_ < config_.max_consecutive_errors) return;
  lose_link(now, std::string(what) + " " + std::to_string(consecutive_errors_) + " times in a row");
}

}  // namespace sov::belt_link

#include "sov/belt_output/null_transport.h"

#include "sov/belt/protocol.hpp"

namespace sov::belt_output {

void NullTransport::service(belt_link::Clock::time_point) {
  if (state_ == belt_link::LinkState::kUp) return;
  state_ = belt_link::LinkState::kUp;
  ++counters_.opens;
}

Status NullTransport::send(std::span<const std::uint8_t> frame, belt_link::Clock::time_point) {
  if (state_ != belt_link::LinkState::kUp) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kIo, "null: link not up");
  }
  const belt::Result<belt::FrameInfo> info = belt::check_frame(frame);
  if (!info.ok() || info.value.size != frame.size()) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kInvalidInput, "null: not one valid frame");
  }
  ++counters_.frames_sent;
  counters_.bytes_sent += frame.size();
  return {};
}

}  // namespace sov::belt_output

#include "sov/belt_output/recording_transport.h"

#include "sov/belt/protocol.hpp"

namespace sov::belt_output {

void RecordingTransport::service(belt_link::Clock::time_point) {
  if (state_ == belt_link::LinkState::kUp) return;
  state_ = belt_link::LinkState::kUp;
  ++counters_.opens;
}

Status RecordingTransport::send(std::span<const std::uint8_t> frame, belt_link::Clock::time_point now) {
  if (state_ != belt_link::LinkState::kUp) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kIo, "record: link not up");
  }
  const belt::Result<belt::FrameInfo> info = belt::check_frame(frame);
  if (!info.ok() || info.value.size != frame.size()) {
    ++counters_.send_errors;
    return make_error(ErrorCode::kInvalidInput, "record: not one valid frame");
  }
  ++counters_.frames_sent;
  counters_.bytes_sent += frame.size();
  if (sink_) sink_(frame, now);
  return {};
}

}  // namespace sov::belt_output

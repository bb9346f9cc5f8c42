#include "sov/belt_link/frame_queue.h"

#include "sov/belt/protocol.hpp"

namespace sov::belt_link {

bool is_one_frame(std::span<const std::uint8_t> bytes) {
  const auto info = belt::check_frame(bytes);
  return info.ok() && info.value.size == bytes.size();
}

void FrameQueue::push(std::span<const std::uint8_t> frame, TransportCounters& counters) {
  if (frames_.size() >= kMaxQueuedFrames) {
    frames_.pop_front();
    ++counters.rx_queue_drops;
  }
  frames_.emplace_back(frame.begin(), frame.end());
  ++counters.frames_received;
}

std::optional<std::vector<std::uint8_t>> FrameQueue::pop() {
  if (frames_.empty()) return std::nullopt;
  auto frame = std::move(frames_.front());
  frames_.pop_front();
  return frame;
}

}  // namespace sov::belt_link

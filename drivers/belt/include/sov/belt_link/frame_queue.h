#pragma once
// \brief What every Transport does with whole frames: checks that a buffer is exactly one CRC-valid
// protocol frame, and keeps received ones in a bounded queue until receive() takes them.

#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "sov/belt_link/transport.h"

namespace sov::belt_link {

/// \brief True when `bytes` is exactly one frame that passes the magic, length and CRC checks.
bool is_one_frame(std::span<const std::uint8_t> bytes);

class FrameQueue {
 public:
  /// \brief Appends a copy of `frame` and counts it in frames_received; beyond kMaxQueuedFrames the
  /// oldest is dropped and counted in rx_queue_drops.
  void push(std::span<const std::uint8_t> frame, TransportCounters& counters);
  std::optional<std::vector<std::uint8_t>> pop();

 private:
  std::deque<std::vector<std::uint8_t>> frames_;
};

}  // namespace sov::belt_link

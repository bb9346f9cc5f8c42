#include "sov/belt_fw/output_queue.hpp"

namespace sov::belt::fw {

bool OutputQueue::pop(std::span<const std::uint8_t>& frame) {
  if (size_ == 0) {
    frame = {};
    return false;
  }
  frame = {slots_[head_].bytes, slots_[head_].len};
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

}  // namespace sov::belt::fw

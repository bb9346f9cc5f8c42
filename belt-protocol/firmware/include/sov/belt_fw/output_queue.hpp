// Frames the belt sends (BeltStatus, Ack), waiting for the caller to put them on its transport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "sov/belt/protocol.hpp"

namespace sov::belt::fw {

/// \brief A fixed ring of encoded protocol frames; full = the new frame is dropped (counted).
class OutputQueue {
 public:
  static constexpr std::size_t kCapacity = 8;
  static constexpr std::size_t kSlotSize = kFrameOverhead + kBeltStatusSize;  // the largest belt frame

  /// \brief Encodes and queues one frame; false when the queue is full or encoding failed.
  template <typename Body>
  bool push(std::uint16_t seq, const Body& body) {
    if (size_ == kCapacity) {
      ++dropped_;
      return false;
    }
    Slot& s = slots_[(head_ + size_) % kCapacity];
    const Result<std::size_t> r = encode(seq, body, s.bytes);
    if (!r.ok()) {
      ++dropped_;
      return false;
    }
    s.len = r.value;
    ++size_;
    return true;
  }

  /// \brief The oldest frame, valid until the next push(); false when empty.
  bool pop(std::span<const std::uint8_t>& frame);

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::uint32_t dropped() const { return dropped_; }

 private:
  struct Slot {
    std::uint8_t bytes[kSlotSize];
    std::size_t len;
  };
  Slot slots_[kCapacity]{};
  std::size_t head_ = 0, size_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace sov::belt::fw

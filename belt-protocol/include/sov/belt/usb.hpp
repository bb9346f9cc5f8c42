// USB bulk framing: one protocol frame per bulk transfer. The transfer is the frame's bytes split into
// max-packet-size packets and ends with a short packet; a zero-length packet (ZLP) is sent when the
// frame is an exact multiple of the max packet size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "sov/belt/protocol.hpp"

namespace sov::belt {

inline constexpr std::size_t kUsbFullSpeedMps = 64;
inline constexpr std::size_t kUsbHighSpeedMps = 512;

/// \brief True when a transfer of n bytes needs a trailing ZLP to end it.
constexpr bool usb_needs_zlp(std::size_t n, std::size_t mps) {
  return n % mps == 0;
}
/// \brief Packets (including the ZLP) a frame of n bytes takes.
constexpr std::size_t usb_packet_count(std::size_t n, std::size_t mps) {
  return n / mps + 1;
}

/// \brief Yields the packets of one transfer (a view into the frame; the last one may be empty = ZLP).
class UsbPacketizer {
 public:
  UsbPacketizer(std::span<const std::uint8_t> frame, std::size_t mps) : frame_(frame), mps_(mps) {}
  /// \brief False when the transfer is complete.
  bool next(std::span<const std::uint8_t>& packet);

 private:
  std::span<const std::uint8_t> frame_;
  std::size_t mps_;
  std::size_t pos_ = 0;
  bool finished_ = false;
};

struct UsbStats {
  std::uint32_t frames = 0;
  std::uint32_t frame_errors = 0;   // transfer not exactly one CRC-valid frame
  std::uint32_t overflows = 0;      // transfer longer than kMaxFrameSize
  std::uint32_t packet_errors = 0;  // packet longer than the max packet size
};

/// \brief Device-side assembler: packets in, one frame per transfer out.
class UsbBulkAssembler {
 public:
  enum class Event : std::uint8_t { kNone, kFrame, kError };
  explicit UsbBulkAssembler(std::size_t mps) : mps_(mps) {}
  /// \brief Feeds one received packet. On kFrame, frame() holds the frame until the next push.
  Event push(std::span<const std::uint8_t> packet);
  [[nodiscard]] std::span<const std::uint8_t> frame() const { return {buf_, done_len_}; }
  [[nodiscard]] const UsbStats& stats() const { return stats_; }
  void reset();

 private:
  std::uint8_t buf_[kMaxFrameSize];
  std::size_t mps_;
  std::size_t len_ = 0, done_len_ = 0;
  bool overflow_ = false;
  UsbStats stats_;
};

}  // namespace sov::belt

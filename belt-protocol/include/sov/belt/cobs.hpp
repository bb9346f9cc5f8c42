// Serial framing: every frame is COBS-encoded and followed by one 0x00 delimiter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "sov/belt/protocol.hpp"

namespace sov::belt {

/// Worst-case COBS size of n bytes (one code byte a 254-byte run, plus the first).
constexpr std::size_t cobs_max_encoded_size(std::size_t n) {
  return n + n / 254 + 1;
}
inline constexpr std::size_t kMaxSerialFrameSize = cobs_max_encoded_size(kMaxFrameSize) + 1;

/// \brief COBS-encodes `in` (no delimiter); value = bytes written.
Result<std::size_t> cobs_encode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);
/// \brief Decodes one COBS block without its delimiter; `out` may alias `in` (in-place). kBadValue when
/// `in` contains 0x00 or a code runs past its end.
Result<std::size_t> cobs_decode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);
/// \brief COBS(frame) + 0x00, ready for the UART; value = bytes written.
Result<std::size_t> serial_encode(std::span<const std::uint8_t> frame, std::span<std::uint8_t> out);

struct SerialStats {
  std::uint32_t frames = 0;        // CRC-valid frames delivered
  std::uint32_t cobs_errors = 0;   // blocks that were not valid COBS
  std::uint32_t frame_errors = 0;  // valid COBS, but bad magic/length/CRC or trailing bytes
  std::uint32_t crc_errors = 0;    // the part of frame_errors that failed only the CRC
  std::uint32_t overflows = 0;     // blocks longer than kMaxSerialFrameSize
};

/// \brief Delimiter-driven deframer: bytes in, CRC-valid frames out. A 0x00 always resynchronises.
class SerialDeframer {
 public:
  /// \brief Takes bytes up to and including the first delimiter; returns how many were taken.
  /// When `frame` is non-empty a whole valid frame was completed (valid until the next push()).
  std::size_t push(std::span<const std::uint8_t> data, std::span<const std::uint8_t>& frame);
  void reset();
  [[nodiscard]] const SerialStats& stats() const { return stats_; }

 private:
  std::uint8_t buf_[kMaxSerialFrameSize];
  std::size_t len_ = 0;
  bool overflow_ = false;
  SerialStats stats_;
};

}  // namespace sov::belt

// Resynchronising parser for a raw byte stream of frames (no transport framing): hunts for the magic,
// checks length and CRC, and on any failure slides one byte on, so garbage, truncated frames and bit
// errors cost at most the damaged frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "sov/belt/protocol.hpp"

namespace sov::belt {

struct StreamStats {
  std::uint32_t frames = 0;           // CRC-valid frames delivered
  std::uint32_t bytes_discarded = 0;  // bytes skipped while hunting for a frame
  std::uint32_t crc_errors = 0;       // candidate frames whose CRC failed
  std::uint32_t length_errors = 0;    // candidate headers with an impossible length
};

/// \brief Usage: `n = push(data)`; then `while (next(frame)) ...`; repeat with data.subspan(n).
class StreamParser {
 public:
  /// \brief Appends bytes; returns how many were taken (fewer than offered only when the buffer is full,
  /// which next() always resolves).
  std::size_t push(std::span<const std::uint8_t> data);
  /// \brief Extracts the next CRC-valid frame; `frame` stays valid until the next push() or next().
  bool next(std::span<const std::uint8_t>& frame);
  /// \brief Like next(), for when the link has gone idle (no byte for longer than a frame takes): an
  /// incomplete candidate cannot complete any more, so it is skipped instead of waited for. This bounds
  /// the delay a corrupted length field causes. When it returns false the buffer is empty.
  bool flush(std::span<const std::uint8_t>& frame);
  /// \brief Drops everything buffered (e.g. after a link reset).
  void reset();
  [[nodiscard]] const StreamStats& stats() const { return stats_; }

 private:
  bool scan(std::span<const std::uint8_t>& frame, bool idle);
  void compact();
  void drop(std::size_t n);
  std::uint8_t buf_[kMaxFrameSize];
  std::size_t head_ = 0, tail_ = 0, consumed_ = 0;
  StreamStats stats_;
};

}  // namespace sov::belt

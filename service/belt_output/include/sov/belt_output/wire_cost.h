#pragma once
// \brief What one protocol frame costs on each transport (docs/belt-protocol.md section 8): serial
// bytes after COBS and the delimiter, classic CAN frames and their worst-case bits with bit stuffing
// (Davis et al. 2007), USB full-speed packets. The bandwidth figures of the spec and of
// sov-bench-belt-output come from here.

#include <cstddef>
#include <cstdint>

namespace sov::belt_output {

struct WireCost {
  std::size_t frame_bytes = 0;
  std::size_t serial_bytes = 0;    ///< COBS-encoded plus the 0x00 delimiter (worst case for the length)
  std::size_t can_frames = 0;      ///< classic CAN, 8-byte data fields
  std::size_t can_bits = 0;        ///< worst case, 11-bit identifiers, interframe space included
  std::size_t usb_fs_packets = 0;  ///< 64-byte packets, a zero-length packet when the length is a multiple
};

/// \brief Worst-case bits of one classic CAN data frame with an 11-bit id and n data bytes:
/// 8n + 47 + floor((34 + 8n - 1) / 4).
constexpr std::size_t can_frame_bits(std::size_t n) {
  return 8 * n + 47 + (34 + 8 * n - 1) / 4;
}

/// \brief The cost of a frame of `frame_bytes` bytes on every transport.
WireCost wire_cost(std::size_t frame_bytes);

}  // namespace sov::belt_output

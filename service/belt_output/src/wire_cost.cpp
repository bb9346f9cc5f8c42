#include "sov/belt_output/wire_cost.h"

#include "sov/belt/can.hpp"
#include "sov/belt/cobs.hpp"

namespace sov::belt_output {

WireCost wire_cost(std::size_t frame_bytes) {
  WireCost c;
  c.frame_bytes = frame_bytes;
  c.serial_bytes = belt::cobs_max_encoded_size(frame_bytes) + 1;
  c.can_frames = belt::can_segment_count(frame_bytes, belt::kCanClassicMtu);
  constexpr std::size_t kPerSegment = belt::kCanClassicMtu - 1;  // one PCI byte a CAN frame
  const std::size_t full = frame_bytes / kPerSegment;
  const std::size_t rest = frame_bytes % kPerSegment;
  c.can_bits = full * can_frame_bits(belt::kCanClassicMtu) + (rest ? can_frame_bits(1 + rest) : 0);
  constexpr std::size_t kMps = 64;
  c.usb_fs_packets = frame_bytes / kMps + 1;  // the last packet is short, or a ZLP
  return c;
}

}  // namespace sov::belt_output

// CAN / CAN FD segmentation. Each CAN frame carries one PCI byte then up to 7 (classic) or 63 (FD)
// bytes of the protocol frame. PCI: bit7 SOT (first segment), bit6 EOT (last), bits5..0 segment index
// mod 64. No Linux headers: frames are an id + a data buffer + a length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "sov/belt/protocol.hpp"

namespace sov::belt {

inline constexpr std::uint8_t kPciSot = 0x80;
inline constexpr std::uint8_t kPciEot = 0x40;
inline constexpr std::uint8_t kPciIndexMask = 0x3F;
inline constexpr std::size_t kCanClassicMtu = 8;
inline constexpr std::size_t kCanFdMtu = 64;
inline constexpr std::uint8_t kCanFdPadding = 0x00;

// Default 11-bit identifiers (lower = higher priority); configurable by the integrator.
inline constexpr std::uint32_t kCanIdHostControl = 0x120;  // Heartbeat, Config
inline constexpr std::uint32_t kCanIdHostScene = 0x121;    // SceneFrame
inline constexpr std::uint32_t kCanIdBelt = 0x128;         // BeltStatus, Ack

/// \brief CAN FD data length for a DLC code 0..15 (0..8, 12, 16, 20, 24, 32, 48, 64).
std::size_t can_dlc_to_len(std::uint8_t dlc);
/// \brief Smallest DLC whose length holds n bytes (n <= 64).
std::uint8_t can_len_to_dlc(std::size_t n);
/// \brief Number of CAN frames for a protocol frame of n bytes with the given MTU (8 or 64).
constexpr std::size_t can_segment_count(std::size_t n, std::size_t mtu) {
  return (n + mtu - 2) / (mtu - 1);
}

/// \brief Splits one protocol frame into CAN data fields.
class CanSegmenter {
 public:
  /// \param mtu kCanClassicMtu or kCanFdMtu; `frame` must outlive the segmenter.
  CanSegmenter(std::span<const std::uint8_t> frame, std::size_t mtu);
  /// \brief Writes the next CAN data field into out[0..mtu); value = data length (for FD already
  /// rounded up to a valid DLC length and padded). value 0 when all segments are out.
  Result<std::size_t> next(std::span<std::uint8_t> out);
  [[nodiscard]] bool done() const { return pos_ >= frame_.size(); }

 private:
  std::span<const std::uint8_t> frame_;
  std::size_t mtu_;
  std::size_t pos_ = 0;
  std::uint8_t index_ = 0;
};

struct CanStats {
  std::uint32_t frames = 0;           // CRC-valid frames delivered
  std::uint32_t duplicates = 0;       // repeated segment ignored
  std::uint32_t sequence_errors = 0;  // lost or reordered segment: transfer dropped
  std::uint32_t orphans = 0;          // continuation without a transfer in progress
  std::uint32_t aborted = 0;          // a new SOT while a transfer was in progress
  std::uint32_t frame_errors = 0;     // bad magic/length/CRC or too short/long
};

/// \brief Reassembles one CAN id's transfers (a sender finishes one transfer per id before the next).
class CanChannel {
 public:
  enum class Event : std::uint8_t { kNone, kFrame, kError };
  /// \brief Feeds one CAN data field. On kFrame, frame() holds a CRC-valid protocol frame until the next
  /// push.
  Event push(std::span<const std::uint8_t> data);
  [[nodiscard]] std::span<const std::uint8_t> frame() const { return {buf_, done_len_}; }
  [[nodiscard]] Error last_error() const { return last_error_; }
  [[nodiscard]] const CanStats& stats() const { return stats_; }
  void reset();

 private:
  Event fail(Error e, std::uint32_t& counter);
  std::uint8_t buf_[kMaxFrameSize];
  std::size_t len_ = 0, done_len_ = 0, expected_ = 0;
  std::uint8_t last_index_ = 0;
  bool active_ = false;
  Error last_error_ = Error::kOk;
  CanStats stats_;
};

/// \brief Several CanChannels keyed by CAN id (e.g. the host's control and scene ids). An id without a
/// channel claims a free one on its SOT; when none is free, the least recently used is taken over.
template <std::size_t N>
class CanReassembler {
 public:
  /// \brief Feeds one received CAN frame; on kFrame, frame() holds the frame (valid until the next push).
  CanChannel::Event push(std::uint32_t can_id, std::span<const std::uint8_t> data) {
    ++clock_;
    std::size_t slot = N;
    for (std::size_t i = 0; i < N; ++i) {
      if (used_[i] && ids_[i] == can_id) slot = i;
    }
    if (slot == N) {
      if (data.empty() || (data[0] & kPciSot) == 0) return CanChannel::Event::kNone;  // orphan, ignore
      slot = 0;
      for (std::size_t i = 0; i < N; ++i) {
        if (!used_[i]) {
          slot = i;
          break;
        }
        if (last_use_[i] < last_use_[slot]) slot = i;
      }
      used_[slot] = true;
      ids_[slot] = can_id;
      channels_[slot].reset();
    }
    last_use_[slot] = clock_;
    last_slot_ = slot;
    return channels_[slot].push(data);
  }
  [[nodiscard]] std::span<const std::uint8_t> frame() const { return channels_[last_slot_].frame(); }
  [[nodiscard]] std::uint32_t frame_id() const { return ids_[last_slot_]; }

 private:
  CanChannel channels_[N];
  std::uint32_t ids_[N]{};
  std::uint32_t last_use_[N]{};
  bool used_[N]{};
  std::uint32_t clock_ = 0;
  std::size_t last_slot_ = 0;
};

}  // namespace sov::belt

#pragma once
// \brief The host's link to the haptic belt: one interface, one backend per physical transport
// (USB CDC-ACM serial, SocketCAN, libusb vendor bulk) and a fake for unit tests, chosen in one place
// (make_transport). Every backend is a state machine with a deadline on every transfer, reconnect
// with backoff, and counters the technician console prints.
//
// A transport moves whole protocol frames (belt-protocol/, docs/belt-protocol.md): send() takes one
// CRC-valid frame and applies the transport's own framing (COBS + 0x00 delimiter, CAN segments, one
// USB bulk transfer); service() reads what the belt sent, de-frames it and queues the decoded frames.
// Nothing blocks longer than the configured deadlines; nothing throws.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sov/common/result.h"

namespace sov::belt_link {

using Clock = std::chrono::steady_clock;

/// Link states, shared by every backend.
///  kClosed  -> (service) kOpening: opening the device / socket / interface
///  kOpening -> kUp on success, kBackoff on failure
///  kUp      -> kBackoff after a fatal I/O error, a vanished device, bus-off, or
///              TransportConfig::max_consecutive_errors failed transfers in a row
///  kBackoff -> kOpening when the backoff delay has passed (delay doubles from backoff_min to
///              backoff_max, reset to backoff_min after a successful open)
enum class LinkState : std::uint8_t { kClosed, kOpening, kUp, kBackoff };

std::string_view to_string(LinkState s);

struct TransportConfig {
  std::chrono::milliseconds send_timeout{20};    // one frame's whole transfer
  std::chrono::milliseconds receive_timeout{0};  // service() waits at most this long for input
  std::chrono::milliseconds backoff_min{100};
  std::chrono::milliseconds backoff_max{2000};
  std::uint32_t max_consecutive_errors = 3;
};

/// Received frames a transport holds until receive() takes them; beyond it the oldest are dropped
/// (the belt controls how much it sends, so the host bounds what it keeps).
inline constexpr std::size_t kMaxQueuedFrames = 64;

/// Counters since the transport was created; never reset by a reconnect.
struct TransportCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t bytes_sent = 0;       // on the wire, transport framing included
  std::uint64_t send_timeouts = 0;    // a send() whose deadline passed
  std::uint64_t send_errors = 0;      // other failed sends (I/O error, link down)
  std::uint64_t frames_received = 0;  // CRC-valid protocol frames de-framed from the belt
  std::uint64_t bytes_received = 0;
  std::uint64_t rx_discarded_bytes = 0;  // garbage skipped while resynchronising
  std::uint64_t rx_bad_frames = 0;       // CRC, length, COBS, CAN sequence or DLC errors
  std::uint64_t rx_queue_drops = 0;      // valid frames dropped, oldest first, beyond kMaxQueuedFrames
  std::uint64_t opens = 0;               // successful (re)opens
  std::uint64_t open_failures = 0;
  std::uint64_t link_losses = 0;  // kUp -> kBackoff transitions
};

class Transport {
 public:
  virtual ~Transport() = default;

  /// "serial:/dev/ttyACM0", "can:can0", "usb:1d6b:0104", "fake".
  [[nodiscard]] virtual std::string describe() const = 0;

  /// Advances the state machine at `now`: opens or reopens when the backoff allows, reads and
  /// de-frames whatever the belt sent (waiting at most receive_timeout). Never blocks longer.
  virtual void service(Clock::time_point now) = 0;

  /// Sends one complete protocol frame with this transport's framing within send_timeout.
  /// kTimeout when the deadline passed, kIo when the link is not up or the write failed (the state
  /// machine then counts it and may drop the link), kInvalidInput when `frame` is not a valid frame.
  virtual Status send(std::span<const std::uint8_t> frame, Clock::time_point now) = 0;

  /// The next CRC-valid protocol frame received from the belt (whole frame, header to CRC), if any.
  virtual std::optional<std::vector<std::uint8_t>> receive() = 0;

  [[nodiscard]] virtual LinkState state() const = 0;
  [[nodiscard]] virtual const TransportCounters& counters() const = 0;

  /// Backend-specific lines for the technician console (bus error counters, the last open error);
  /// empty when there is nothing beyond state() and counters().
  [[nodiscard]] virtual std::string status_details() const { return {}; }
};

}  // namespace sov::belt_link

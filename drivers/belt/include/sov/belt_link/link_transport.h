#pragma once
// \brief The state machine every real belt backend shares (serial, SocketCAN, libusb): open on
// service(), backoff with doubling delay after a failed open or a lost link, a deadline on every
// transfer, a bounded receive queue and the counters. A backend only supplies the four device steps.

#include <cstddef>
#include <string>

#include "sov/belt_link/frame_queue.h"
#include "sov/belt_link/transport.h"

namespace sov::belt_link {

/// What one backend I/O step reported.
enum class IoStatus : std::uint8_t {
  kOk,       // done (for a read: whatever was there was consumed, possibly nothing)
  kTimeout,  // the deadline passed before the transfer completed
  kError,    // the transfer failed; the device is still there
  kGone,     // the device vanished (EIO/ENXIO/HUP, bus-off, LIBUSB_ERROR_NO_DEVICE): drop the link
};

class LinkTransport : public Transport {
 public:
  void service(Clock::time_point now) final;
  Status send(std::span<const std::uint8_t> frame, Clock::time_point now) final;
  std::optional<std::vector<std::uint8_t>> receive() final;
  [[nodiscard]] LinkState state() const final { return state_; }
  [[nodiscard]] const TransportCounters& counters() const final { return counters_; }

  /// \brief Why the last open failed or the link was lost (empty while nothing went wrong).
  [[nodiscard]] const std::string& last_error() const { return last_error_; }
  /// "last_error=..." when there is one.
  [[nodiscard]] std::string status_details() const override;
  /// \brief When the next open is tried while in kBackoff.
  [[nodiscard]] Clock::time_point retry_at() const { return retry_at_; }

 protected:
  explicit LinkTransport(const TransportConfig& config) : config_(config), delay_(config.backoff_min) {}

  /// Opens and configures the device; an error moves the machine to kBackoff.
  virtual Status open_link() = 0;
  /// Releases the device; called after a failed open, a lost link and by the backend's destructor.
  virtual void close_link() = 0;
  /// Reads what arrived until `deadline` (or nothing when there is none), de-frames it and hands
  /// each valid frame to deliver(). kOk also when nothing arrived.
  virtual IoStatus poll_link(Clock::time_point deadline) = 0;
  /// Writes one valid frame with the backend's framing, finishing by `deadline`.
  virtual IoStatus write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) = 0;
  /// True when the backend knows the device is back (a hotplug arrival): retry before the backoff ends.
  virtual bool device_arrived() { return false; }

  /// Queues one CRC-valid frame for receive() and counts it.
  void deliver(std::span<const std::uint8_t> frame);
  TransportCounters& mutable_counters() { return counters_; }
  [[nodiscard]] const TransportConfig& config() const { return config_; }

 private:
  void try_open(Clock::time_point now);
  void back_off(Clock::time_point now, std::string why);
  void lose_link(Clock::time_point now, std::string why);
  void transfer_failed(Clock::time_point now, const char* what);

  TransportConfig config_;
  TransportCounters counters_;
  LinkState state_ = LinkState::kClosed;
  std::chrono::milliseconds delay_;
  Clock::time_point retry_at_{};
  std::uint32_t consecutive_errors_ = 0;
  std::string last_error_;
  FrameQueue rx_;
};

}  // namespace sov::belt_link

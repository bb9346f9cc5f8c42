#pragma once
// \brief The belt over a USB vendor bulk interface (docs/belt-protocol.md 5.3): one protocol frame
// per bulk transfer, a zero-length packet when a frame is a multiple of the max packet size, IN
// polled with a short timeout, a stalled endpoint cleared, an unplugged device (kNoDevice) dropping
// the link until it is enumerated again (at once on a hotplug arrival, else after the backoff).

#include <memory>
#include <string>
#include <vector>

#include "sov/belt_link/link_transport.h"
#include "sov/belt_link/usb_device.h"

namespace sov::belt_link {

/// Counters beyond TransportCounters, for the technician console.
struct UsbCounters {
  std::uint64_t stalls_cleared = 0;  // clear_halt() after a stalled endpoint
  std::uint64_t zlps_sent = 0;       // zero-length packets ending a transfer
  std::uint64_t stray_zlps = 0;      // zero-length IN transfers, ignored
};

class UsbTransport final : public LinkTransport {
 public:
  /// \param name what describe() returns, e.g. "usb:1d6b:0104".
  UsbTransport(std::unique_ptr<UsbDevice> device, std::string name, const TransportConfig& config);
  ~UsbTransport() override;
  UsbTransport(const UsbTransport&) = delete;
  UsbTransport& operator=(const UsbTransport&) = delete;

  [[nodiscard]] std::string describe() const override { return name_; }
  [[nodiscard]] std::string status_details() const override;
  [[nodiscard]] const UsbCounters& usb_counters() const { return usb_; }

 protected:
  Status open_link() override;
  void close_link() override;
  IoStatus poll_link(Clock::time_point deadline) override;
  IoStatus write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) override;
  bool device_arrived() override { return device_->arrived(); }

 private:
  /// One IN transfer's outcome; true when another read may follow at once.
  bool take_in(UsbStatus st, std::size_t n, IoStatus& out);
  IoStatus after_failure(UsbStatus st, UsbDevice::Endpoint ep);
  IoStatus send_zlp(Clock::time_point deadline);

  std::unique_ptr<UsbDevice> device_;
  std::string name_;
  std::size_t mps_ = 0;
  bool terminate_ = false;  // a timed-out OUT transfer was cut at a packet boundary: end it with a ZLP first
  std::vector<std::uint8_t> rx_buf_;
  UsbCounters usb_;
};

}  // namespace sov::belt_link

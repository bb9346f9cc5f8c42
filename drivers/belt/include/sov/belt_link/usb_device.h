#pragma once
// \brief The USB layer under the libusb belt transport: one vendor-specific interface with a bulk OUT
// and a bulk IN endpoint. The real implementation is libusb (make_libusb_device); tests use a fake,
// so the transport's state machine is tested without hardware.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "sov/common/result.h"

namespace sov::belt_link {

/// What one USB operation reported (libusb's errors, reduced to what the transport reacts to).
enum class UsbStatus : std::uint8_t {
  kOk,
  kTimeout,   // LIBUSB_ERROR_TIMEOUT (`transferred` may still be > 0)
  kStall,     // LIBUSB_ERROR_PIPE: the endpoint halted; clear_halt() before the next transfer
  kNoDevice,  // LIBUSB_ERROR_NO_DEVICE: unplugged
  kOverflow,  // LIBUSB_ERROR_OVERFLOW: the device sent more than the buffer holds
  kError,     // anything else
};

/// Which device to use.
struct UsbMatch {
  bool by_id = false;  // false: the first device with a vendor-class (0xFF) interface with bulk IN + OUT
  std::uint16_t vid = 0, pid = 0;
};

/// \brief "1d6b:0104": lower-case hex, as lsusb prints it.
std::string usb_id_string(std::uint16_t vid, std::uint16_t pid);

class UsbDevice {
 public:
  enum class Endpoint : std::uint8_t { kIn, kOut };

  virtual ~UsbDevice() = default;
  /// \brief Enumerates, opens the first matching device and claims its vendor bulk interface.
  /// kNotFound when none is attached.
  virtual Status open() = 0;
  virtual void close() = 0;
  /// \brief wMaxPacketSize of the bulk endpoints (64 at full speed, 512 at high speed); valid once open.
  [[nodiscard]] virtual std::size_t max_packet_size() const = 0;
  /// \brief One bulk OUT transfer of `data` (empty: a zero-length packet).
  virtual UsbStatus bulk_out(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout,
                             std::size_t& transferred) = 0;
  /// \brief One bulk IN transfer into `buf` (ends at a short packet or when `buf` is full).
  virtual UsbStatus bulk_in(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout,
                            std::size_t& transferred) = 0;
  virtual UsbStatus clear_halt(Endpoint ep) = 0;
  /// \brief True once after a matching device was plugged in, where the platform reports hotplug.
  virtual bool arrived() { return false; }
};

/// \brief The libusb implementation (hotplug where libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)).
std::unique_ptr<UsbDevice> make_libusb_device(const UsbMatch& match);

}  // namespace sov::belt_link

// UsbDevice on libusb-1.0: enumeration by VID:PID or by the first vendor-class interface with bulk
// IN + OUT endpoints, claim (detaching a kernel driver), synchronous bulk transfers with timeouts,
// hotplug arrivals where libusb supports them.
#include <libusb.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "sov/belt_link/usb_device.h"

namespace sov::belt_link {
namespace {

UsbStatus map_status(int r) {
  switch (r) {
    case LIBUSB_SUCCESS: return UsbStatus::kOk;
    case LIBUSB_ERROR_TIMEOUT: return UsbStatus::kTimeout;
    case LIBUSB_ERROR_PIPE: return UsbStatus::kStall;
    case LIBUSB_ERROR_NO_DEVICE: return UsbStatus::kNoDevice;
    case LIBUSB_ERROR_OVERFLOW: return UsbStatus::kOverflow;
    default: return UsbStatus::kError;
  }
}

Error usb_error(const std::string& what, int r) {
  const ErrorCode code =
      r == LIBUSB_ERROR_NO_DEVICE || r == LIBUSB_ERROR_NOT_FOUND ? ErrorCode::kNotFound : ErrorCode::kIo;
  return make_error(code, what + ": " + libusb_error_name(r));
}

/// The vendor bulk interface of one device, if it has one.
struct BulkInterface {
  int number = -1;
  std::uint8_t ep_in = 0, ep_out = 0;
  std::size_t mps = 0;
};

BulkInterface find_bulk_interface(libusb_device* dev) {
  BulkInterface out;
  libusb_config_descriptor* cfg = nullptr;
  if (libusb_get_active_config_descriptor(dev, &cfg) != LIBUSB_SUCCESS) return out;
  for (int i = 0; i < cfg->bNumInterfaces && out.number < 0; ++i) {
    const libusb_interface& itf = cfg->interface[i];
    if (itf.num_altsetting < 1) continue;
    const libusb_interface_descriptor& alt = itf.altsetting[0];
    if (alt.bInterfaceClass != LIBUSB_CLASS_VENDOR_SPEC) continue;
    BulkInterface cand;
    for (int e = 0; e < alt.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = alt.endpoint[e];
      if ((ep.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) != LIBUSB_TRANSFER_TYPE_BULK) continue;
      if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_DIR_MASK) == LIBUSB_ENDPOINT_IN) {
        cand.ep_in = ep.bEndpointAddress;
      } else {
        cand.ep_out = ep.bEndpointAddress;
      }
      cand.mps = ep.wMaxPacketSize & 0x7FF;
    }
    if (cand.ep_in != 0 && cand.ep_out != 0) {
      cand.number = alt.bInterfaceNumber;
      out = cand;
    }
  }
  libusb_free_config_descriptor(cfg);
  return out;
}

class LibusbDevice final : public UsbDevice {
 public:
  explicit LibusbDevice(const UsbMatch& match) : match_(match) {}
  ~LibusbDevice() override {
    close();
    if (ctx_ != nullptr) {
      if (hotplug_registered_) libusb_hotplug_deregister_callback(ctx_, hotplug_);
      libusb_exit(ctx_);
    }
  }
  LibusbDevice(const LibusbDevice&) = delete;
  LibusbDevice& operator=(const LibusbDevice&) = delete;

  Status open() override {
    if (ctx_ == nullptr) {
      const int r = libusb_init(&ctx_);
      if (r != LIBUSB_SUCCESS) {
        ctx_ = nullptr;
        return usb_error("libusb_init", r);
      }
      register_hotplug();
    }
    libusb_device** list = nullptr;
    const ssize_t count = libusb_get_device_list(ctx_, &list);
    if (count < 0) return usb_error("libusb_get_device_list", static_cast<int>(count));
    Status st = make_error(ErrorCode::kNotFound, "no belt on USB (" + what() + ")");
    for (ssize_t i = 0; i < count && handle_ == nullptr; ++i) {
      libusb_device_descriptor desc{};
      if (libusb_get_device_descriptor(list[i], &desc) != LIBUSB_SUCCESS) continue;
      if (match_.by_id && (desc.idVendor != match_.vid || desc.idProduct != match_.pid)) continue;
      const BulkInterface itf = find_bulk_interface(list[i]);
      if (itf.number < 0) continue;
      st = claim(list[i], itf);
    }
    libusb_free_device_list(list, 1);
    return st;
  }

  void close() override {
    if (handle_ == nullptr) return;
    (void)libusb_release_interface(handle_, itf_.number);
    libusb_close(handle_);
    handle_ = nullptr;
  }

  [[nodiscard]] std::size_t max_packet_size() const override { return itf_.mps; }

  UsbStatus bulk_out(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout,
                     std::size_t& transferred) override {
    return transfer(itf_.ep_out, const_cast<std::uint8_t*>(data.data()), data.size(), timeout, transferred);
  }
  UsbStatus bulk_in(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout,
                    std::size_t& transferred) override {
    return transfer(itf_.ep_in, buf.data(), buf.size(), timeout, transferred);
  }
  UsbStatus clear_halt(Endpoint ep) override {
    if (handle_ == nullptr) return UsbStatus::kNoDevice;
    return map_status(libusb_clear_halt(handle_, ep == Endpoint::kIn ? itf_.ep_in : itf_.ep_out));
  }

  bool arrived() override {
    if (!hotplug_registered_) return false;
    timeval zero{0, 0};
    (void)libusb_handle_events_timeout_completed(ctx_, &zero, nullptr);
    return std::exchange(arrived_, false);
  }

 private:
  [[nodiscard]] std::string what() const {
    if (!match_.by_id) return "first vendor-class bulk interface";
    return usb_id_string(match_.vid, match_.pid);
  }

  Status claim(libusb_device* dev, const BulkInterface& itf) {
    int r = libusb_open(dev, &handle_);
    if (r != LIBUSB_SUCCESS) {
      handle_ = nullptr;
      return usb_error("libusb_open " + what() + " (udev rule for the belt?)", r);
    }
    (void)libusb_set_auto_detach_kernel_driver(handle_, 1);
    r = libusb_claim_interface(handle_, itf.number);
    if (r != LIBUSB_SUCCESS) {
      libusb_close(handle_);
      handle_ = nullptr;
      return usb_error("libusb_claim_interface " + what(), r);
    }
    itf_ = itf;
    return {};
  }

  UsbStatus transfer(std::uint8_t ep, std::uint8_t* data, std::size_t n, std::chrono::milliseconds timeout,
                     std::size_t& transferred) {
    transferred = 0;
    if (handle_ == nullptr) return UsbStatus::kNoDevice;
    int done = 0;
    const int r = libusb_bulk_transfer(handle_, ep, data, static_cast<int>(n), &done,
                                       static_cast<unsigned>(std::max<std::int64_t>(timeout.count(), 1)));
    transferred = static_cast<std::size_t>(std::max(done, 0));
    return map_status(r);
  }

  void register_hotplug() {
    if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) == 0) return;
    const int r = libusb_hotplug_register_callback(
        ctx_, LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED, LIBUSB_HOTPLUG_NO_FLAGS,
        match_.by_id ? match_.vid : LIBUSB_HOTPLUG_MATCH_ANY,
        match_.by_id ? match_.pid : LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
        &LibusbDevice::on_hotplug, this, &hotplug_);
    hotplug_registered_ = r == LIBUSB_SUCCESS;
  }
  static int LIBUSB_CALL on_hotplug(libusb_context*, libusb_device*, libusb_hotplug_event, void* self) {
    static_cast<LibusbDevice*>(self)->arrived_ = true;
    return 0;  // stay registered
  }

  UsbMatch match_;
  libusb_context* ctx_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  BulkInterface itf_;
  libusb_hotplug_callback_handle hotplug_{};
  bool hotplug_registered_ = false;
  bool arrived_ = false;
};

}  // namespace

std::string usb_id_string(std::uint16_t vid, std::uint16_t pid) {
  char id[16];
  std::snprintf(id, sizeof id, "%04x:%04x", vid, pid);
  return id;
}

std::unique_ptr<UsbDevice> make_libusb_device(const UsbMatch& match) {
  return std::make_unique<LibusbDevice>(match);
}

}  // namespace sov::belt_link

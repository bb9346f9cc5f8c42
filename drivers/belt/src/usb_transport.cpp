#include "sov/belt_link/usb_transport.h"

#include <algorithm>

#include "sov/belt/usb.hpp"
#include "sov/belt_link/frame_queue.h"

namespace sov::belt_link {
namespace {

/// A libusb timeout for what is left until `deadline`; at least 1 ms, since 0 means "wait forever".
std::chrono::milliseconds usb_timeout(Clock::time_point deadline) {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
  return std::max(left, std::chrono::milliseconds(1));
}

constexpr std::size_t kMaxInTransfersPerService = 16;

}  // namespace

UsbTransport::UsbTransport(std::unique_ptr<UsbDevice> device, std::string name, const TransportConfig& config)
    : LinkTransport(config), device_(std::move(device)), name_(std::move(name)) {}

UsbTransport::~UsbTransport() {
  close_link();
}

std::string UsbTransport::status_details() const {
  std::string out =
      "usb mps=" + std::to_string(mps_) + " stalls_cleared=" + std::to_string(usb_.stalls_cleared) +
      " zlps_sent=" + std::to_string(usb_.zlps_sent) + " stray_zlps=" + std::to_string(usb_.stray_zlps);
  const std::string base = LinkTransport::status_details();
  return base.empty() ? out : out + "\n" + base;
}

Status UsbTransport::open_link() {
  const Status st = device_->open();
  if (!st.ok()) return st;
  mps_ = device_->max_packet_size();
  if (mps_ == 0 || mps_ > 1024) {
    return make_error(ErrorCode::kUnsupported, name_ + ": bulk max packet size " + std::to_string(mps_));
  }
  // A whole number of packets that holds the largest frame: one IN transfer is then one frame, and a
  // longer (bad) transfer fills the buffer and is discarded instead of overflowing.
  rx_buf_.assign((belt::kMaxFrameSize + mps_ - 1) / mps_ * mps_, 0);
  terminate_ = false;
  return {};
}

void UsbTransport::close_link() {
  device_->close();
}

IoStatus UsbTransport::poll_link(Clock::time_point deadline) {
  IoStatus out = IoStatus::kOk;
  for (std::size_t i = 0; i < kMaxInTransfersPerService; ++i) {
    std::size_t n = 0;
    // The first read waits up to the deadline; the rest only take what is already there.
    const auto timeout = i == 0 ? usb_timeout(deadline) : std::chrono::milliseconds(1);
    const UsbStatus st = device_->bulk_in(rx_buf_, timeout, n);
    if (!take_in(st, n, out)) break;
  }
  return out;
}

bool UsbTransport::take_in(UsbStatus st, std::size_t n, IoStatus& out) {
  TransportCounters& c = mutable_counters();
  c.bytes_received += n;
  switch (st) {
    case UsbStatus::kOk:
    case UsbStatus::kTimeout:
      if (n == 0) {
        if (st == UsbStatus::kOk) ++usb_.stray_zlps;
        return st == UsbStatus::kOk;  // a stray ZLP is ignored; a timeout means nothing is there
      }
      if (st == UsbStatus::kOk && n <= belt::kMaxFrameSize && is_one_frame({rx_buf_.data(), n})) {
        deliver({rx_buf_.data(), n});
        return true;
      }
      ++c.rx_bad_frames;  // short, garbage, several frames, overlong, or cut off by the timeout
      c.rx_discarded_bytes += n;
      return st == UsbStatus::kOk;
    case UsbStatus::kOverflow:
      ++c.rx_bad_frames;
      c.rx_discarded_bytes += n;
      return true;
    case UsbStatus::kStall:
    case UsbStatus::kNoDevice:
    case UsbStatus::kError: out = after_failure(st, UsbDevice::Endpoint::kIn); return false;
  }
  return false;
}

IoStatus UsbTransport::after_failure(UsbStatus st, UsbDevice::Endpoint ep) {
  if (st == UsbStatus::kNoDevice) return IoStatus::kGone;
  if (st == UsbStatus::kStall) {
    const UsbStatus cleared = device_->clear_halt(ep);
    if (cleared == UsbStatus::kNoDevice) return IoStatus::kGone;
    if (cleared == UsbStatus::kOk) ++usb_.stalls_cleared;
  }
  return st == UsbStatus::kTimeout ? IoStatus::kTimeout : IoStatus::kError;
}

IoStatus UsbTransport::send_zlp(Clock::time_point deadline) {
  std::size_t n = 0;
  const UsbStatus st = device_->bulk_out({}, usb_timeout(deadline), n);
  if (st != UsbStatus::kOk) return after_failure(st, UsbDevice::Endpoint::kOut);
  ++usb_.zlps_sent;
  return IoStatus::kOk;
}

IoStatus UsbTransport::write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) {
  if (terminate_) {
    const IoStatus st = send_zlp(deadline);
    if (st != IoStatus::kOk) return st;
    terminate_ = false;
  }
  std::size_t n = 0;
  const UsbStatus st = device_->bulk_out(frame, usb_timeout(deadline), n);
  mutable_counters().bytes_sent += n;
  if (st != UsbStatus::kOk || n != frame.size()) {
    // Part of the frame went out as whole packets: the belt is still collecting that transfer.
    terminate_ = n > 0 && n < frame.size();
    return after_failure(st == UsbStatus::kOk ? UsbStatus::kError : st, UsbDevice::Endpoint::kOut);
  }
  if (belt::usb_needs_zlp(frame.size(), mps_)) return send_zlp(deadline);
  return IoStatus::kOk;
}

}  // namespace sov::belt_link

// A scripted UsbDevice for the USB transport's tests: plug state, enumeration failures, scripted IN
// transfers and OUT results, a record of every OUT transfer and clear_halt().
#pragma once

#include <deque>
#include <vector>

#include "../belt_protocol/test_util.hpp"
#include "sov/belt_link/usb_device.h"

namespace sov::belt_link::test {

using belt::test::Bytes;

struct FakeUsbState {
  bool plugged = true;
  bool arrived = false;
  int open_failures_left = 0;  // the next opens fail as if enumeration found nothing usable
  std::size_t mps = 64;
  struct In {
    UsbStatus status;
    Bytes data;
  };
  std::deque<In> in;  // scripted IN transfers; empty: the read times out with nothing
  struct Out {
    UsbStatus status;
    std::size_t transferred;
  };
  std::deque<Out> out_results;  // scripted OUT results; empty: the transfer succeeds whole
  std::vector<Bytes> out;       // every OUT transfer that completed (a ZLP is an empty one)
  int opens = 0, closes = 0, in_halts_cleared = 0, out_halts_cleared = 0;
  bool is_open = false;
};

class FakeUsbDevice final : public UsbDevice {
 public:
  explicit FakeUsbDevice(FakeUsbState& s) : s_(s) {}
  Status open() override {
    ++s_.opens;
    if (!s_.plugged) return make_error(ErrorCode::kNotFound, "no belt on USB");
    if (s_.open_failures_left > 0) {
      --s_.open_failures_left;
      return make_error(ErrorCode::kIo, "libusb_claim_interface: LIBUSB_ERROR_BUSY");
    }
    s_.is_open = true;
    return {};
  }
  void close() override {
    if (s_.is_open) ++s_.closes;
    s_.is_open = false;
  }
  [[nodiscard]] std::size_t max_packet_size() const override { return s_.mps; }
  UsbStatus bulk_out(std::span<const std::uint8_t> data, std::chrono::milliseconds, std::size_t& n) override {
    n = 0;
    if (!s_.plugged || !s_.is_open) return UsbStatus::kNoDevice;
    if (!s_.out_results.empty()) {
      const auto r = s_.out_results.front();
      s_.out_results.pop_front();
      n = r.transferred;
      return r.status;
    }
    n = data.size();
    s_.out.emplace_back(data.begin(), data.end());
    return UsbStatus::kOk;
  }
  UsbStatus bulk_in(std::span<std::uint8_t> buf, std::chrono::milliseconds, std::size_t& n) override {
    n = 0;
    if (!s_.plugged || !s_.is_open) return UsbStatus::kNoDevice;
    if (s_.in.empty()) return UsbStatus::kTimeout;
    const auto r = s_.in.front();
    s_.in.pop_front();
    n = std::min(r.data.size(), buf.size());
    std::copy_n(r.data.begin(), n, buf.begin());
    return r.data.size() > buf.size() ? UsbStatus::kOverflow : r.status;
  }
  UsbStatus clear_halt(Endpoint ep) override {
    if (!s_.plugged) return UsbStatus::kNoDevice;
    ++(ep == Endpoint::kIn ? s_.in_halts_cleared : s_.out_halts_cleared);
    return UsbStatus::kOk;
  }
  bool arrived() override { return std::exchange(s_.arrived, false); }

 private:
  FakeUsbState& s_;
};

}  // namespace sov::belt_link::test

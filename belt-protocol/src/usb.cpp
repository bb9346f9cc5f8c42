#include "sov/belt/usb.hpp"

#include "byte_copy.hpp"

namespace sov::belt {

bool UsbPacketizer::next(std::span<const std::uint8_t>& packet) {
  if (finished_ || mps_ == 0) return false;
  const std::size_t remaining = frame_.size() - pos_;
  const std::size_t take = remaining < mps_ ? remaining : mps_;
  packet = frame_.subspan(pos_, take);
  pos_ += take;
  finished_ = take < mps_;  // a short packet (or ZLP) ends the transfer
  return true;
}

void UsbBulkAssembler::reset() {
  len_ = done_len_ = 0;
  overflow_ = false;
}

UsbBulkAssembler::Event UsbBulkAssembler::push(std::span<const std::uint8_t> packet) {
  done_len_ = 0;
  if (packet.size() > mps_) {
    ++stats_.packet_errors;
    reset();
    return Event::kError;
  }
  if (overflow_ || len_ + packet.size() > sizeof(buf_)) {
    overflow_ = true;
  } else {
    copy_bytes(buf_ + len_, packet.data(), packet.size());
    len_ += packet.size();
  }
  if (packet.size() == mps_) return Event::kNone;  // the transfer goes on
  const std::size_t n = len_;
  const bool overflowed = overflow_;
  reset();
  if (overflowed) {
    ++stats_.overflows;
    return Event::kError;
  }
  if (n == 0) return Event::kNone;  // a stray ZLP
  const Result<FrameInfo> f = check_frame({buf_, n});
  if (!f.ok() || f.value.size != n) {
    ++stats_.frame_errors;
    return Event::kError;
  }
  ++stats_.frames;
  done_len_ = n;
  return Event::kFrame;
}

}  // namespace sov::belt

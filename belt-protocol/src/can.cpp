#include "sov/belt/can.hpp"

#include "byte_copy.hpp"

namespace sov::belt {

namespace {
constexpr std::uint8_t kDlcLen[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
}

std::size_t can_dlc_to_len(std::uint8_t dlc) {
  return kDlcLen[dlc & 0x0F];
}

std::uint8_t can_len_to_dlc(std::size_t n) {
  for (std::uint8_t dlc = 0; dlc < 15; ++dlc) {
    if (kDlcLen[dlc] >= n) return dlc;
  }
  return 15;
}

CanSegmenter::CanSegmenter(std::span<const std::uint8_t> frame, std::size_t mtu)
    : frame_(frame), mtu_(mtu >= 2 && mtu <= kCanFdMtu ? mtu : kCanClassicMtu) {}

Result<std::size_t> CanSegmenter::next(std::span<std::uint8_t> out) {
  if (done()) return {0, Error::kOk};
  if (out.size() < mtu_) return {0, Error::kBufferTooSmall};
  const std::size_t remaining = frame_.size() - pos_;
  const std::size_t take = remaining < mtu_ - 1 ? remaining : mtu_ - 1;
  std::uint8_t pci = index_ & kPciIndexMask;
  if (pos_ == 0) pci |= kPciSot;
  if (take == remaining) pci |= kPciEot;
  out[0] = pci;
  copy_bytes(out.data() + 1, frame_.data() + pos_, take);
  std::size_t n = 1 + take;
  if (mtu_ > kCanClassicMtu) {
    const std::size_t padded = can_dlc_to_len(can_len_to_dlc(n));
    while (n < padded) out[n++] = kCanFdPadding;
  }
  pos_ += take;
  index_ = static_cast<std::uint8_t>((index_ + 1) & kPciIndexMask);
  return {n, Error::kOk};
}

CanChannel::Event CanChannel::fail(Error e, std::uint32_t& counter) {
  ++counter;
  last_error_ = e;
  active_ = false;
  return Event::kError;
}

void CanChannel::reset() {
  len_ = done_len_ = expected_ = 0;
  last_index_ = 0;
  active_ = false;
}

CanChannel::Event CanChannel::push(std::span<const std::uint8_t> data) {
  done_len_ = 0;
  if (data.empty()) {
    ++stats_.frame_errors;
    last_error_ = Error::kTruncated;
    return Event::kError;  // a DLC 0 frame carries no PCI; the transfer in progress survives it
  }
  const std::uint8_t pci = data[0];
  const std::uint8_t index = pci & kPciIndexMask;
  const bool eot = (pci & kPciEot) != 0;
  if ((pci & kPciSot) != 0) {
    if (active_) ++stats_.aborted;
    if (index != 0) return fail(Error::kSequence, stats_.sequence_errors);
    active_ = true;
    len_ = expected_ = 0;
    last_index_ = 0;
  } else {
    if (!active_) {
      ++stats_.orphans;
      return Event::kNone;
    }
    if (index == last_index_) {
      ++stats_.duplicates;  // a CAN controller may deliver a frame twice
      return Event::kNone;
    }
    if (index != ((last_index_ + 1) & kPciIndexMask)) return fail(Error::kSequence, stats_.sequence_errors);
    last_index_ = index;
  }

  const std::span<const std::uint8_t> body = data.subspan(1);
  const std::size_t space = sizeof(buf_) - len_;
  const std::size_t copied = body.size() < space ? body.size() : space;
  copy_bytes(buf_ + len_, body.data(), copied);
  len_ += copied;
  const std::size_t excess = body.size() - copied;

  if (expected_ == 0 && len_ >= kHeaderSize) {
    const Result<FrameInfo> h = check_frame({buf_, kHeaderSize});
    if (h.error != Error::kTruncated) return fail(h.error, stats_.frame_errors);
    expected_ = h.value.size;
  }
  if (expected_ == 0) {
    return eot ? fail(Error::kTruncated, stats_.frame_errors) : Event::kNone;
  }
  if (len_ + excess >= expected_) {
    if (!eot) return fail(Error::kBadLength, stats_.frame_errors);  // the completing segment must be EOT
    len_ = expected_;                                               // drop CAN FD padding
    if (!check_frame({buf_, len_}).ok()) return fail(Error::kBadCrc, stats_.frame_errors);
    active_ = false;
    done_len_ = len_;
    ++stats_.frames;
    return Event::kFrame;
  }
  return eot ? fail(Error::kTruncated, stats_.frame_errors) : Event::kNone;
}

}  // namespace sov::belt

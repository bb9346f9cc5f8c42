#include "sov/belt/stream_parser.hpp"

#include "byte_copy.hpp"

namespace sov::belt {

std::size_t StreamParser::push(std::span<const std::uint8_t> data) {
  drop(consumed_);
  consumed_ = 0;
  if (tail_ == sizeof(buf_)) compact();
  const std::size_t space = sizeof(buf_) - tail_;
  const std::size_t n = data.size() < space ? data.size() : space;
  copy_bytes(buf_ + tail_, data.data(), n);
  tail_ += n;
  return n;
}

bool StreamParser::next(std::span<const std::uint8_t>& frame) {
  return scan(frame, false);
}

bool StreamParser::flush(std::span<const std::uint8_t>& frame) {
  return scan(frame, true);
}

bool StreamParser::scan(std::span<const std::uint8_t>& frame, bool idle) {
  drop(consumed_);
  consumed_ = 0;
  for (;;) {
    // Hunt for the magic; a lone kMagic0 at the end may be the start of one.
    while (head_ < tail_ && !(buf_[head_] == kMagic0 && (head_ + 1 == tail_ || buf_[head_ + 1] == kMagic1))) {
      ++head_;
      ++stats_.bytes_discarded;
    }
    const std::span<const std::uint8_t> avail(buf_ + head_, tail_ - head_);
    const Result<FrameInfo> r = check_frame(avail);
    if (r.ok()) {
      frame = avail.first(r.value.size);
      consumed_ = r.value.size;
      ++stats_.frames;
      return true;
    }
    if (head_ == tail_) {
      head_ = tail_ = 0;
      return false;
    }
    if (r.error == Error::kTruncated && !idle) return false;
    if (r.error == Error::kBadCrc) ++stats_.crc_errors;
    if (r.error == Error::kBadLength) ++stats_.length_errors;
    // Not a frame after all: slide one byte and hunt again.
    ++head_;
    ++stats_.bytes_discarded;
  }
}

void StreamParser::reset() {
  head_ = tail_ = consumed_ = 0;
}

void StreamParser::drop(std::size_t n) {
  head_ += n;
  if (head_ == tail_) head_ = tail_ = 0;
}

void StreamParser::compact() {
  move_bytes(buf_, buf_ + head_, tail_ - head_);
  tail_ -= head_;
  head_ = 0;
}

}  // namespace sov::belt

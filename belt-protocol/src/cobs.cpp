#include "sov/belt/cobs.hpp"

namespace sov::belt {

Result<std::size_t> cobs_encode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  if (out.empty()) return {0, Error::kBufferTooSmall};
  std::size_t code_pos = 0, o = 1;
  std::uint8_t code = 1;
  for (const std::uint8_t b : in) {
    if (b != 0) {
      if (o >= out.size()) return {0, Error::kBufferTooSmall};
      out[o++] = b;
      ++code;
    }
    if (b == 0 || code == 0xFF) {
      if (o >= out.size()) return {0, Error::kBufferTooSmall};
      out[code_pos] = code;
      code_pos = o++;
      code = 1;
    }
  }
  out[code_pos] = code;
  return {o, Error::kOk};
}

Result<std::size_t> cobs_decode(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
  std::size_t i = 0, o = 0;
  while (i < in.size()) {
    const std::uint8_t code = in[i++];
    if (code == 0 || i + code - 1 > in.size()) return {0, Error::kBadValue};
    if (o + code - 1 > out.size()) return {0, Error::kBufferTooSmall};
    for (std::size_t k = 1; k < code; ++k) {
      const std::uint8_t b = in[i++];
      if (b == 0) return {0, Error::kBadValue};
      out[o++] = b;  // o < i always, so in-place decoding is safe
    }
    if (code != 0xFF && i < in.size()) {
      if (o >= out.size()) return {0, Error::kBufferTooSmall};
      out[o++] = 0;
    }
  }
  return {o, Error::kOk};
}

Result<std::size_t> serial_encode(std::span<const std::uint8_t> frame, std::span<std::uint8_t> out) {
  if (out.empty()) return {0, Error::kBufferTooSmall};
  Result<std::size_t> r = cobs_encode(frame, out.first(out.size() - 1));
  if (!r.ok()) return r;
  out[r.value++] = 0;
  return r;
}

std::size_t SerialDeframer::push(std::span<const std::uint8_t> data, std::span<const std::uint8_t>& frame) {
  frame = {};
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::uint8_t b = data[i];
    if (b != 0) {
      if (len_ == sizeof(buf_)) {
        overflow_ = true;
      } else if (!overflow_) {
        buf_[len_++] = b;
      }
      continue;
    }
    // Delimiter: whatever was collected is one block.
    const std::size_t n = len_;
    len_ = 0;
    if (overflow_) {
      overflow_ = false;
      ++stats_.overflows;
      return i + 1;
    }
    if (n == 0) continue;  // idle delimiters
    const Result<std::size_t> r = cobs_decode({buf_, n}, {buf_, n});
    if (!r.ok()) {
      ++stats_.cobs_errors;
      return i + 1;
    }
    const Result<FrameInfo> f = check_frame({buf_, r.value});
    if (!f.ok() || f.value.size != r.value) {
      ++stats_.frame_errors;
      if (f.error == Error::kBadCrc) ++stats_.crc_errors;
      return i + 1;
    }
    ++stats_.frames;
    frame = {buf_, r.value};
    return i + 1;
  }
  return data.size();
}

void SerialDeframer::reset() {
  len_ = 0;
  overflow_ = false;
}

}  // namespace sov::belt

// Plain byte loops, so the library needs no libc (the compiler may still lower them to memcpy).
#pragma once

#include <cstddef>
#include <cstdint>

namespace sov::belt {

inline void copy_bytes(std::uint8_t* dst, const std::uint8_t* src, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
}
// Forward copy; safe for overlapping ranges with dst <= src.
inline void move_bytes(std::uint8_t* dst, const std::uint8_t* src, std::size_t n) {
  copy_bytes(dst, src, n);
}

}  // namespace sov::belt

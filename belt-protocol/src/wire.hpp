// Little-endian field access by shifts (never memcpy of structs), internal to the library.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sov::belt::wire {

inline void put_u8(std::uint8_t* p, std::size_t& o, std::uint8_t v) {
  p[o++] = v;
}
inline void put_u16(std::uint8_t* p, std::size_t& o, std::uint16_t v) {
  p[o++] = static_cast<std::uint8_t>(v);
  p[o++] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_i16(std::uint8_t* p, std::size_t& o, std::int16_t v) {
  put_u16(p, o, static_cast<std::uint16_t>(v));
}
inline void put_u32(std::uint8_t* p, std::size_t& o, std::uint32_t v) {
  put_u16(p, o, static_cast<std::uint16_t>(v));
  put_u16(p, o, static_cast<std::uint16_t>(v >> 16));
}
inline void put_u64(std::uint8_t* p, std::size_t& o, std::uint64_t v) {
  put_u32(p, o, static_cast<std::uint32_t>(v));
  put_u32(p, o, static_cast<std::uint32_t>(v >> 32));
}

inline std::uint8_t get_u8(const std::uint8_t* p, std::size_t& o) {
  return p[o++];
}
inline std::uint16_t get_u16(const std::uint8_t* p, std::size_t& o) {
  const auto v = static_cast<std::uint16_t>(p[o] | (p[o + 1] << 8));
  o += 2;
  return v;
}
inline std::int16_t get_i16(const std::uint8_t* p, std::size_t& o) {
  return static_cast<std::int16_t>(get_u16(p, o));
}
inline std::uint32_t get_u32(const std::uint8_t* p, std::size_t& o) {
  const std::uint32_t lo = get_u16(p, o);
  return lo | (static_cast<std::uint32_t>(get_u16(p, o)) << 16);
}
inline std::uint64_t get_u64(const std::uint8_t* p, std::size_t& o) {
  const std::uint64_t lo = get_u32(p, o);
  return lo | (static_cast<std::uint64_t>(get_u32(p, o)) << 32);
}

}  // namespace sov::belt::wire

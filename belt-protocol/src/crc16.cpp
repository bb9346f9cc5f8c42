#include "sov/belt/crc16.hpp"

namespace sov::belt {

namespace {
// Nibble table for poly 0x1021: 32 bytes of flash instead of 512.
constexpr std::uint16_t kNibble[16] = {0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7,
                                       0x8108, 0x9129, 0xA14A, 0xB16B, 0xC18C, 0xD1AD, 0xE1CE, 0xF1EF};
}  // namespace

std::uint16_t crc16_update(std::uint16_t crc, std::span<const std::uint8_t> data) {
  for (const std::uint8_t b : data) {
    crc = static_cast<std::uint16_t>((crc << 4) ^ kNibble[((crc >> 12) ^ (b >> 4)) & 0x0F]);
    crc = static_cast<std::uint16_t>((crc << 4) ^ kNibble[((crc >> 12) ^ (b & 0x0F)) & 0x0F]);
  }
  return crc;
}

}  // namespace sov::belt

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, not reflected, xorout 0; check("123456789") = 0x29B1.
#pragma once

#include <cstdint>
#include <span>

namespace sov::belt {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// \brief Continues a CRC-16/CCITT-FALSE over `data`; start with kCrcInit.
std::uint16_t crc16_update(std::uint16_t crc, std::span<const std::uint8_t> data);

inline std::uint16_t crc16(std::span<const std::uint8_t> data) {
  return crc16_update(kCrcInit, data);
}

}  // namespace sov::belt

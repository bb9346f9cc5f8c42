// Host-side helpers from physical units to wire units: round half away from zero, clamp to range,
// NaN to the "unknown"/neutral value. No libm needed.
#pragma once

#include <cstdint>

#include "sov/belt/protocol.hpp"

namespace sov::belt {

namespace detail {
constexpr long round_clamp(float v, long lo, long hi, long nan_value) {
  if (!(v == v)) return nan_value;  // NaN
  if (v <= static_cast<float>(lo)) return lo;
  if (v >= static_cast<float>(hi)) return hi;
  return v < 0 ? -static_cast<long>(-v + 0.5f) : static_cast<long>(v + 0.5f);
}
}  // namespace detail

/// \brief Degrees to centidegrees; (180, 540] and [-540, -180) wrap once, beyond that clamps.
constexpr std::int16_t azimuth_to_cdeg(float deg) {
  if (deg > 180.0f && deg <= 540.0f) {
    deg -= 360.0f;
  } else if (deg < -180.0f && deg >= -540.0f) {
    deg += 360.0f;
  }
  return static_cast<std::int16_t>(detail::round_clamp(deg * 100.0f, kAzimuthMinCdeg, kAzimuthMaxCdeg, 0));
}
/// \brief Degrees, clamped to [-90, 90], to centidegrees.
constexpr std::int16_t elevation_to_cdeg(float deg) {
  return static_cast<std::int16_t>(
      detail::round_clamp(deg * 100.0f, kElevationMinCdeg, kElevationMaxCdeg, 0));
}
/// \brief Metres to millimetres; negative -> 0, beyond 65.534 m or NaN -> kDistanceUnknown.
constexpr std::uint16_t distance_to_mm(float m) {
  if (!(m == m) || m * 1000.0f >= 65534.5f) return kDistanceUnknown;
  return static_cast<std::uint16_t>(detail::round_clamp(m * 1000.0f, 0, 65534, kDistanceUnknown));
}
/// \brief Metres to millimetres for sizes; NaN -> 0 (unknown), clamp to 65535.
constexpr std::uint16_t size_to_mm(float m) {
  return static_cast<std::uint16_t>(detail::round_clamp(m * 1000.0f, 0, 65535, 0));
}
/// \brief Fraction 0..1 to 0..255.
constexpr std::uint8_t fraction_to_u8(float f) {
  return static_cast<std::uint8_t>(detail::round_clamp(f * 255.0f, 0, 255, 0));
}
constexpr float cdeg_to_deg(std::int16_t cdeg) {
  return static_cast<float>(cdeg) / 100.0f;
}
constexpr float mm_to_m(std::uint16_t mm) {
  return static_cast<float>(mm) / 1000.0f;
}

}  // namespace sov::belt

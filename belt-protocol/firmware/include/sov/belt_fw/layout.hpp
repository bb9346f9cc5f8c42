// Where the belt's actuators sit, and which of them an azimuth falls on.
#pragma once

#include <cstdint>

#include "sov/belt/protocol.hpp"

namespace sov::belt::fw {

/// One row of actuators: actuator i at first_azimuth_cdeg + i * spacing_cdeg (clockwise, wrapped).
/// count * spacing_cdeg = 36000 is a closed ring; anything less is an arc with two ends.
struct ActuatorLayout {
  std::uint8_t count = 8;               // 1 .. kMaxActuators
  std::int16_t first_azimuth_cdeg = 0;  // actuator 0; 0 = straight ahead
  std::uint16_t spacing_cdeg = 4500;    // 0 .. 36000
  bool interpolate = true;              // split an object between the two neighbours it lies between
  bool operator==(const ActuatorLayout&) const = default;
};

/// \brief count in 1 .. 32, spacing <= 36000, first azimuth in range.
bool valid(const ActuatorLayout& l);

/// \brief Wraps any angle in cdeg into (-18000, 18000].
std::int32_t wrap_cdeg(std::int32_t a);

/// \brief Azimuth of actuator i, wrapped.
std::int16_t actuator_azimuth_cdeg(const ActuatorLayout& l, std::uint8_t i);

/// \brief True when the actuators close the ring (count * spacing within count cdeg of 360 deg).
bool is_ring(const ActuatorLayout& l);

/// The actuators an azimuth drives: the nearest, and with interpolation its neighbour on the object's
/// side. weight is out of kWeightOne; the weights sum to kWeightOne.
struct Placement {
  static constexpr std::uint16_t kWeightOne = 256;
  std::uint8_t n = 0;
  std::uint8_t index[2]{};
  std::uint16_t weight[2]{};
};

/// \brief Linear panning between the two actuators that enclose `azimuth_cdeg`; beyond the ends of an
/// arc the end actuator takes the whole weight.
Placement place(const ActuatorLayout& l, std::int32_t azimuth_cdeg);

}  // namespace sov::belt::fw

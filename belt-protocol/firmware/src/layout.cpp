#include "sov/belt_fw/layout.hpp"

namespace sov::belt::fw {

namespace {
std::int32_t abs32(std::int32_t v) {
  return v < 0 ? -v : v;
}
}  // namespace

bool valid(const ActuatorLayout& l) {
  return l.count >= 1 && l.count <= kMaxActuators && l.spacing_cdeg <= 36000 &&
         l.first_azimuth_cdeg >= kAzimuthMinCdeg && l.first_azimuth_cdeg <= kAzimuthMaxCdeg;
}

std::int32_t wrap_cdeg(std::int32_t a) {
  a %= 36000;
  if (a > 18000) a -= 36000;
  if (a <= -18000) a += 36000;
  return a;
}

std::int16_t actuator_azimuth_cdeg(const ActuatorLayout& l, std::uint8_t i) {
  return static_cast<std::int16_t>(wrap_cdeg(static_cast<std::int32_t>(l.first_azimuth_cdeg) +
                                             static_cast<std::int32_t>(i) * l.spacing_cdeg));
}

bool is_ring(const ActuatorLayout& l) {
  const std::int32_t span = static_cast<std::int32_t>(l.count) * l.spacing_cdeg;
  return l.count >= 2 && abs32(span - 36000) <= l.count;
}

Placement place(const ActuatorLayout& l, std::int32_t azimuth_cdeg) {
  Placement p;
  if (l.count == 0) return p;
  // Nearest actuator and the signed offset of the azimuth from it (+ = clockwise of it).
  std::uint8_t best = 0;
  std::int32_t best_d = wrap_cdeg(azimuth_cdeg - actuator_azimuth_cdeg(l, 0));
  for (std::uint8_t i = 1; i < l.count; ++i) {
    const std::int32_t d = wrap_cdeg(azimuth_cdeg - actuator_azimuth_cdeg(l, i));
    if (abs32(d) < abs32(best_d)) {
      best = i;
      best_d = d;
    }
  }
  p.n = 1;
  p.index[0] = best;
  p.weight[0] = Placement::kWeightOne;
  if (!l.interpolate || l.count < 2 || best_d == 0 || l.spacing_cdeg == 0) return p;

  const bool ring = is_ring(l);
  const std::int32_t ring_gap = 36000 - static_cast<std::int32_t>(l.count - 1) * l.spacing_cdeg;
  std::int32_t gap = l.spacing_cdeg;
  std::uint8_t other = 0;
  if (best_d > 0) {  // between best and best + 1
    if (best + 1 < l.count) {
      other = static_cast<std::uint8_t>(best + 1);
    } else if (ring) {
      other = 0;
      gap = ring_gap;
    } else {
      return p;  // beyond the clockwise end of the arc
    }
  } else {  // between best - 1 and best
    if (best > 0) {
      other = static_cast<std::uint8_t>(best - 1);
    } else if (ring) {
      other = static_cast<std::uint8_t>(l.count - 1);
      gap = ring_gap;
    } else {
      return p;  // beyond the counter-clockwise end of the arc
    }
  }
  if (gap <= 0) return p;
  std::int32_t w_other = abs32(best_d) * Placement::kWeightOne / gap;
  if (w_other > Placement::kWeightOne / 2) w_other = Placement::kWeightOne / 2;
  if (w_other == 0) return p;
  p.n = 2;
  p.index[1] = other;
  p.weight[1] = static_cast<std::uint16_t>(w_other);
  p.weight[0] = static_cast<std::uint16_t>(Placement::kWeightOne - w_other);
  return p;
}

}  // namespace sov::belt::fw

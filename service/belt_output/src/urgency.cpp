#include "sov/belt_output/urgency.h"

#include <algorithm>
#include <cmath>

namespace sov::belt_output {
namespace {

/// 1 at or below `full`, 0 at or above `none`, linear between.
double falling_ramp(double v, double full, double none) {
  if (!(none > full)) return v <= full ? 1.0 : 0.0;
  return std::clamp((none - v) / (none - full), 0.0, 1.0);
}

}  // namespace

std::optional<double> time_to_contact_s(double distance_m, std::optional<double> closing_speed_mps) {
  if (!closing_speed_mps || !(*closing_speed_mps > 0) || !std::isfinite(distance_m)) return std::nullopt;
  return std::max(distance_m, 0.0) / *closing_speed_mps;
}

double urgency(const UrgencyInput& in, const UrgencyConfig& config) {
  const double proximity =
      std::isfinite(in.distance_m) ? falling_ramp(in.distance_m, config.near_m, config.far_m) : 0.0;
  double closing = 0.0;
  if (auto ttc = time_to_contact_s(in.distance_m, in.closing_speed_mps)) {
    closing = falling_ramp(*ttc, config.ttc_urgent_s, config.ttc_none_s);
  }
  double weight = config.weight_obstacle;
  if (in.object_class == scene::ObjectClass::kWall) weight = config.weight_wall;
  if (in.object_class == scene::ObjectClass::kNegative || in.head_height) weight = config.weight_hazard;
  return std::clamp(std::max(proximity, closing) * weight, 0.0, 1.0);
}

}  // namespace sov::belt_output

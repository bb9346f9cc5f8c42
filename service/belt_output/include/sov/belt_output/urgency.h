#pragma once
// \brief The host's fused risk estimate of one object, 0 (none) .. 1 (act now), as the belt's
// SceneFrame carries it in `urgency` (docs/belt-protocol.md 3.1). Near objects, objects closing in
// fast and hazards the cane misses (holes, drop-offs, obstacles at head height) rank highest.

#include <optional>

#include "sov/scene/scene_frame.h"

namespace sov::belt_output {

struct UrgencyConfig {
  double near_m = 0.5;        ///< at or nearer: full proximity
  double far_m = 5.0;         ///< at or beyond: no proximity (the depth of the volume of interest)
  double ttc_urgent_s = 1.0;  ///< time to contact at or below this: full
  double ttc_none_s = 4.0;    ///< time to contact at or above this: nothing from closing speed
  double weight_obstacle = 0.8;
  double weight_wall = 0.6;    ///< walls are shorelines to follow more than threats
  double weight_hazard = 1.0;  ///< negative obstacles and obstacles at head height
};

struct UrgencyInput {
  double distance_m = 0;
  std::optional<double> closing_speed_mps;  ///< > 0 when the object comes closer; unknown: nullopt
  scene::ObjectClass object_class = scene::ObjectClass::kObstacle;
  bool head_height = false;
};

/// \brief max(proximity, time-to-contact term) times the class weight, in [0, 1].
/// A non-finite distance counts as far.
double urgency(const UrgencyInput& in, const UrgencyConfig& config);

/// \brief Seconds until contact at the closing speed; nullopt when not closing in.
std::optional<double> time_to_contact_s(double distance_m, std::optional<double> closing_speed_mps);

}  // namespace sov::belt_output

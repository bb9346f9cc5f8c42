#pragma once
// \brief The named scenarios of sov-sim and the builder that turns (name, seed, walk) into a Scene.

#include <cstdint>
#include <string_view>
#include <vector>

#include "sov/common/result.h"
#include "sov/sim/scene.h"

namespace sov::sim {

/// \brief The scenario `sov-sim` uses when --scenario is not given.
inline constexpr std::string_view kDefaultScenario = "street";

struct ScenarioInfo {
  std::string_view name;
  std::string_view description;  ///< one line
};

/// \brief Every scenario, in a stable order.
const std::vector<ScenarioInfo>& list_scenarios();

/// \brief The walk the scene is built around: the walker goes from y = 0 along +y.
struct WalkInfo {
  double end_y_m = 0;     ///< forward position of the camera at the last frame
  double duration_s = 0;  ///< time of the last frame (the first is at 0)
  double speed_mps = 1.3;
};

/// \brief Builds the named scenario. Deterministic in (name, seed, walk). Solid objects never stand
/// on the walker's path (|x| < 0.5 m) before end_y_m + 1 m, so the camera never enters geometry;
/// holes may lie on the path (the camera stays above the ground plane).
Result<Scene> build_scenario(std::string_view name, std::uint64_t seed, const WalkInfo& walk);

}  // namespace sov::sim

#pragma once
// A scene object from its points: image box, camera-frame box (robust percentiles), distance,
// azimuth, and the classes wall (a near-vertical plane, wide, tall and flat), head height (the
// lower edge above head_height_lower_m) and dynamic.

#include <vector>

#include <Eigen/Core>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// The object of the points `members` (indices into ctx.points), id 0. `scratch` is reused.
scene::SceneObject object_from_points(const FrameContext& ctx, const std::vector<int>& members,
                                      const ObstacleConfig& config, std::vector<float>& scratch);

/// The camera-frame box of an object (centre +- size / 2).
struct ObjectBox {
  Eigen::Vector3f lo, hi;
};
ObjectBox box_of(const scene::SceneObject& object);

}  // namespace sov::segmentation

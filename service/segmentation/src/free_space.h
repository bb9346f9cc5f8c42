#pragma once
// The best free direction (the paper's section 3.3): the obstacles (standing, hanging and
// negative) sampled radially around the camera's foot point in a theta-disparity histogram; the
// free slice at least min_width_m wide closest to the heading, with its azimuth and depth.

#include <optional>
#include <vector>

#include "context.h"
#include "negative_obstacles.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// `point_object` is ObstacleResult::point_object (per point, 0 none).
std::optional<scene::FreeSpace> find_free_space(const FrameContext& ctx, const std::vector<int>& point_object,
                                                const NegativeResult& negatives,
                                                const FreeSpaceConfig& config, const SceneVolume& voi);

}  // namespace sov::segmentation

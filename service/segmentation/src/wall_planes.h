#pragma once
// Walls before the U-disparity: vertical planes (lines in the top view of the heading frame) found
// by RANSAC over a subsample of the obstacle points, kept when their contiguous inliers are at
// least wall_min_width_m wide and wall_min_height_m tall. Their points become regions of their own,
// so a bin or a box standing against a wall (one component with it in the U-disparity) stays an
// object of its own, and a sign sticking out of the wall stays a sign.

#include <cstdint>
#include <vector>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

struct WallPoints {
  std::vector<int> point_wall;  ///< per point: wall 0..count-1, -1 none
  int count = 0;
};

/// Needs the ground (the heading frame); without it no walls.
WallPoints extract_walls(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                         const ObstacleConfig& config);

}  // namespace sov::segmentation

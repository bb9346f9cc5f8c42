#pragma once
// Walls before the U-disparity: vertical planes (lines in the top view of the heading frame) found
// by RANSAC over a subsample of the obstacle points, each candidate refitted to its inliers and the
// best distinct lines checked in turn. A line is a wall when its inliers, in 0.2 m slices along it,
// are a surface: the slices at least wall_min_height_m tall cover at least wall_min_width_m of one
// contiguous run (a trunk and its long branch in one plane are not; a run whose near end the
// image's side cuts needs only wall_cut_min_width_m of slices wall_cut_min_height_m tall, the
// wall beside the path seen between the image's side and a box before it), and the run's ends span at
// least wall_min_view_width_m across the line of sight (a pole's depth smear along its viewing ray
// is not). Their points become regions of their own, so a bin or a box standing against a wall
// (one component with it in the U-disparity) stays an object of its own, a sign sticking out of
// the wall stays a sign, and two walls meeting at a corner stay two walls (region_merge.h).

#include <cstdint>
#include <utility>
#include <vector>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// Two points of a wall's line (camera frame, 1 m above the ground, at the ends of its extent).
using WallEnds = std::pair<Eigen::Vector3f, Eigen::Vector3f>;

struct WallPoints {
  std::vector<int> point_wall;  ///< per point: wall 0..count-1, -1 none
  /// Per point: 1 when a wall hides it (behind the wall where the camera sees the wall at least as
  /// high as the point, less than wall_occluded_depth_m beyond it): stereo's depth noise of the wall,
  /// no surface of its own, so no object's.
  std::vector<std::uint8_t> hidden;
  int count = 0;
  std::vector<WallEnds> ends;  ///< per wall
};

/// Needs the ground (the heading frame); without it no walls. `prior`: the walls of the previous
/// frame moved into this camera frame, tried as candidate lines beside the random ones (a wall
/// found once is not lost to a frame whose random pairs all fell on a sign's plate).
WallPoints extract_walls(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                         const ObstacleConfig& config, const std::vector<WallEnds>& prior = {});

}  // namespace sov::segmentation

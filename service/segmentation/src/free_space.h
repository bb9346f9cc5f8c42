#pragma once
// The best free direction (the paper's section 3.3): the obstacles (standing, hanging and
// negative) sampled radially around the camera's foot point in a theta-disparity map; the free
// corridor at least min_width_m wide closest to the heading, with its azimuth and depth.
//
// The paper builds the map by a polar transform of the image around its bottom-centre pixel and
// weights it by sin(theta) to undo the polar sampling. Here the map is built on the ground, in the
// heading frame at the foot point (forward, lateral), so head roll and pitch do not bend it:
// theta = azimuth (0 ahead, + right), radial bins of range on the ground. Each obstacle point
// weighs its footprint, the surface it stands for, (z * model_pixel_px / f)^2 m^2: the count of
// points on a surface falls with the square of the range while its area does not, so a cell's
// weight is the obstacle surface in it and one threshold (min_cell_area_m2, on a cell and its 3x3
// neighbours) rejects sparse stereo outliers at every range. A cell that blocks stands for its
// points furthest round either way, so an obstacle keeps its angular extent. A confirmed negative
// obstacle's crossing points always block.
//
// The obstacle points are every point of the segmentation set that is not ground and stands
// between min_blocker_height_m and the VOI's top, whether or not the obstacle step made an object
// of it: the area threshold is the free space's own outlier test, and a thin branch or sign the
// obstacle step drops as sparse still stops the wearer. Obstacle points that leave the image (a
// box passing under its bottom edge or beside it as the wearer nears it) are remembered, moved by
// the camera's motion (BlockerMemory), while they are ahead of the foot point.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "context.h"
#include "negative_obstacles.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// \brief A point of an occupied cell of the theta-disparity map on the ground (forward, lateral
/// from the foot point, m).
struct PolarBlocker {
  float forward = 0, lateral = 0;
};

/// The occupied cells of the map: obstacle points (per point `weight`, m^2) and always-blocking
/// points, as ground positions in the heading frame of `ground`.
std::vector<PolarBlocker> polar_blockers(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<float>& weight,
                                         const std::vector<Eigen::Vector3f>& always,
                                         const GroundModel& ground, const FreeSpaceConfig& config,
                                         const SceneVolume& voi);

/// Free depth along `azimuth_deg` (relative to the heading) of a corridor `width_m` wide, capped
/// at max_depth_m: the nearest blocker ahead (or less than behind_m behind the foot point, which
/// blocks at 0) whose offset from the axis is under width / 2.
double corridor_depth(const std::vector<PolarBlocker>& blockers, double azimuth_deg, double width_m,
                      double max_depth_m, double behind_m = 0);

/// \brief The obstacle points of the last frames that are out of the image now, with their
/// weights, in the current camera frame.
class BlockerMemory {
 public:
  /// Moves the remembered points into this frame (ctx.T_curr_prev) and keeps those that project
  /// outside the image, lie less than keep_behind_m behind the foot point and were last seen at
  /// most memory_frames ago; appends them to `points`/`weight` (this frame's obstacle points, one
  /// weight a point), then remembers the kept ones and this frame's points flagged in `remember`.
  /// Without a plane or a known motion it forgets what it held.
  void update(const FrameContext& ctx, const FreeSpaceConfig& config, std::vector<Eigen::Vector3f>& points,
              std::vector<float>& weight, const std::vector<std::uint8_t>& remember);

 private:
  struct Remembered {
    Eigen::Vector3f X;
    float weight = 0;
    int age = 0;  ///< frames since the point was last in the image
  };
  std::vector<Remembered> memory_;
  std::vector<Remembered> kept_;  ///< the next memory while it is built (its room kept)
};

/// What find_free_space needs of the frame's obstacle points: the first part of its work (the
/// most of it), which reads no negative obstacles (segmentation_stage.cpp runs it before them).
struct FreeSpaceBlockers {
  bool valid = false;  ///< false: the config has no azimuth step or no width (no free space)
  GroundModel ground;  ///< the frame's plane, or a level one 1.6 m under the camera without one
  std::vector<PolarBlocker> blockers;  ///< of the obstacle points and the remembered ones
};

/// The frame's blockers; `memory` (may be null) carries obstacle points out of view from frame to
/// frame, and is updated.
FreeSpaceBlockers free_space_blockers(const FrameContext& ctx, const FreeSpaceConfig& config,
                                      const SceneVolume& voi, BlockerMemory* memory = nullptr);

/// The best free direction of the frame, from its blockers and its negative obstacles.
std::optional<scene::FreeSpace> find_free_space(const FreeSpaceBlockers& obstacles,
                                                const NegativeResult& negatives,
                                                const FreeSpaceConfig& config, const SceneVolume& voi);

/// free_space_blockers then find_free_space.
std::optional<scene::FreeSpace> find_free_space(const FrameContext& ctx, const NegativeResult& negatives,
                                                const FreeSpaceConfig& config, const SceneVolume& voi,
                                                BlockerMemory* memory = nullptr);

}  // namespace sov::segmentation

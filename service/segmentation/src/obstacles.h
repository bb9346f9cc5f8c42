#pragma once
// Obstacles from the U-disparity histogram of the non-ground confident and dynamic points (the
// paper's section 3.3): occupancy, dilation and erosion, connected components (u_disparity.h),
// merging of regions close in all three directions (region_merge.h), identifiers transferred to
// the points and refined over the superpixels, object properties and classes (wall, head height,
// dynamic; object_properties.h), identifiers kept across frames through the labels the points
// carried in the previous frame (object_tracker.h).

#include <vector>

#include "context.h"
#include "object_tracker.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"
#include "u_disparity.h"
#include "wall_planes.h"

namespace sov::segmentation {

struct ObstacleResult {
  std::vector<scene::SceneObject> objects;  ///< class obstacle or wall
  std::vector<int> point_object;            ///< per point of ctx.points: object id, 0 none
};

/// \brief A frame's obstacles before their identifiers: what ObstacleSegmenter::find leaves for
/// ObstacleSegmenter::assign_ids.
struct ObstacleCandidates {
  ObstacleResult result;                   ///< the objects, id 0; point_object all 0
  std::vector<TrackCandidate> candidates;  ///< one an object, for the tracker
  std::vector<std::vector<int>> members;   ///< each object's points (indices into ctx.points)
  /// Per object: 1 a hanging one of points no frame confirmed yet (unconfirmed_hanging): reported
  /// only when its track was seen in the previous frame.
  std::vector<std::uint8_t> unconfirmed;
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();  ///< the frame's motion
  // For SOV_OBSTACLES_TIMING's line, printed by assign_ids: find's time and its parts' (walls,
  // histogram, merge, superpixels, objects), the frame's points and its regions before the merge.
  double find_ms[6] = {0, 0, 0, 0, 0, 0};
  std::size_t points = 0;
  int raw_regions = 0;
};

class ObstacleSegmenter {
 public:
  ObstacleSegmenter(const ObstacleConfig& config, const SceneVolume& voi);
  /// find() then assign_ids().
  ObstacleResult process(const FrameContext& ctx, IdAllocator& ids);
  /// The frame's obstacles without their identifiers (the most of the work): draws no id, so it
  /// may run beside another segmenter that draws ids first (the negatives, segmentation_stage.cpp).
  ObstacleCandidates find(const FrameContext& ctx);
  /// The identifiers of find()'s objects (kept across frames by the tracker, new ones from `ids`)
  /// and their points' ids. Every frame's find() is followed by its assign_ids(), in order.
  ObstacleResult assign_ids(ObstacleCandidates found, IdAllocator& ids);

 private:
  ObstacleConfig config_;
  SceneVolume voi_;
  UDisparity u_disparity_;
  ObjectTracker tracker_;
  bool print_timing_ = false;  ///< SOV_OBSTACLES_TIMING set: the part's time a frame on stderr
  std::vector<float> scratch_;
  std::vector<WallEnds> previous_walls_;  ///< last frame's walls, its camera frame
};

/// Is the object of the points `members` a hanging one of unconfirmed points: more than half of
/// them static with a confidence under unconfirmed_confidence (one frame's disparity, the cold
/// start's)?
bool unconfirmed_hanging(const FrameContext& ctx, const std::vector<int>& members,
                         const scene::SceneObject& object, const ObstacleConfig& config);

/// Each superpixel takes the dominant region of its points (`point_region`, -1 none); every
/// selected point on it at that region's depth there (within merge_gap_m + merge_gap_per_m * z of
/// the mean depth of its points on the superpixel) takes that region. No-op without superpixels.
void refine_over_superpixels(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                             const ObstacleConfig& config, int region_count, std::vector<int>& point_region);

/// The height an object is seen with: its image box's rows at its depth (m). Unlike its camera-frame
/// y extent it does not grow with the depth extent when the head is pitched (a streak along the
/// horizon, a few rows tall, reaches far in depth).
double seen_height_m(const FrameContext& ctx, const scene::SceneObject& object);

/// The width an object is seen with: its image box's columns at its depth (m).
double seen_width_m(const FrameContext& ctx, const scene::SceneObject& object);

/// Does the object's image box reach the image's left or right side (within a 2 px block of the
/// fused model)? Then the image cuts it, and it is seen narrower than it is.
bool cut_by_image_side(const FrameContext& ctx, const scene::SceneObject& object);

/// The points just past the VOI's far bound that would be obstacle points inside it: not ground,
/// min_height_m < height <= voi.up_m, within voi.half_width_m sideways, and less than
/// far_bound_gap_m past voi.forward_m (the fusion keeps its model a little deeper than the VOI).
std::vector<int> points_past_far_bound(const FrameContext& ctx, const ObstacleConfig& config,
                                       const SceneVolume& voi);

/// The depth two surfaces may be apart at the VOI's far bound and be one object (region_merge.h's
/// merge_gap_m + merge_gap_per_m * z there).
float far_bound_gap_m(const ObstacleConfig& config, const SceneVolume& voi);

/// Is the object of the points `members` (its image box as `object` has it) the near fringe of a
/// surface past the VOI's far bound? When its deepest point is within far_bound_gap_m of the
/// bound and more than far_bound_max_share of the points of its surface, its own and those of
/// `past` (points_past_far_bound) in its image box less than far_bound_gap_m deeper than it, lie
/// past the bound: then the surface stands beyond the VOI, and the depth noise of stereo (some
/// centimetres at 5 m) put the fringe inside. The VOI's membership is the surface's, not each
/// point's.
bool mostly_past_far_bound(const FrameContext& ctx, const std::vector<int>& members,
                           const scene::SceneObject& object, const std::vector<int>& past,
                           const ObstacleConfig& config, const SceneVolume& voi);

/// Trims each hanging region (before they merge) to the rows it fills (keep_dense_rows), then
/// drops those that fill less than head_height_min_fill of their image box: the sparse halo of
/// stereo fattening beside a trunk or a pole, hanging in the air, would otherwise join the branch
/// it reaches (the region's box then covers the halo, and the branch is lost with it).
void drop_sparse_hanging_regions(const FrameContext& ctx, const ObstacleConfig& config,
                                 UDisparityRegions& regions, std::vector<float>& scratch);

}  // namespace sov::segmentation

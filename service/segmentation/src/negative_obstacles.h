#pragma once
// Negative obstacles (holes, potholes, missing covers, drop-offs, stairs going down): the pixels of
// the current disparity whose 3-D point lies more than `below_m` under the ground plane, placed on
// the ground where their line of sight crosses it (over the hole), grouped in a bird's-eye grid and
// validated by tracking over several frames before they are reported.
//
// The current disparity, not the fused set: the fused set holds the VOI only, and the floor of a
// drop-off or of a deep hole is often beyond it while its near edge is inside. A point P at height
// h < 0 seen from the camera (height d) crosses the ground at P' = P * d / (d - h): the near side
// of the hole, which is where the wearer would step into it. A platform edge or a stair well shows
// as "ground missing": the rows beyond its edge see far below the plane, and their crossings line
// up along the edge. Pixels near an obstacle in the image do not count (occluder_margin_px): the
// disparity there is spread across the obstacle's edge, and the ground behind it is hidden.

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

struct NegativeResult {
  std::vector<scene::SceneObject> objects;  ///< class negative, confirmed ones only
  /// Camera-frame points on the ground plane over the confirmed hazards: blockers of the free space.
  std::vector<Eigen::Vector3f> blockers;
  /// ... and over this frame's candidates not yet confirmed: the free direction turns away from a
  /// possible hole at once (a corridor turned for nothing costs little, one into a hole a fall).
  std::vector<Eigen::Vector3f> tentative_blockers;
  /// Input-size pixels of the confirmed hazards with their object id (for the label image).
  std::vector<std::pair<cv::Point2i, int>> pixels;
  /// The camera's foot point lies over a confirmed hazard (within the box of its points on the
  /// ground, two cells from the nearest of them): the wearer stands at or over the hole, and every
  /// way is blocked at 0 m.
  bool under_foot = false;
};

/// \brief A box on the ground in the heading frame: forward and lateral (m) from the foot point.
struct GroundBox {
  float f0 = 0, f1 = 0, l0 = 0, l1 = 0;
  /// Gap between two boxes (0 when they overlap), the larger of the two axes' gaps.
  float gap(const GroundBox& o) const;
};

/// \brief The pixels (top-left of their `step` block) of camera-frame points that project into the
/// image, and the points themselves; the others in `outside`.
struct Projected {
  std::vector<cv::Point2i> pixels;
  std::vector<Eigen::Vector3f> inside, outside;
};
Projected project_points(const std::vector<Eigen::Vector3f>& pts, const pipeline::RectifiedGeometry& g,
                         int step);

/// Whether the ground box of `pts`, grown by reach_m, holds the foot point and the nearest of them
/// is within reach_m of it.
bool covers_foot_point(const std::vector<Eigen::Vector3f>& pts, const GroundModel& g, float reach_m);

/// The range on the ground (m from the foot point) beyond which the line of sight over a hole's
/// near rim, camera_height_m up, meets its far wall less than below_m down when the hole is
/// possible_hole_width_m long: there a reading between possible_below_m and below_m under the
/// plane may be such a hole (NegativeConfig::possible_below_m).
float possible_from_m(const NegativeConfig& config, float camera_height_m);

/// The depth under the plane (m) that makes a sample whose line of sight crosses the plane
/// range_m from the foot point deep: below_m, or less where the geometry lets a hole
/// possible_hole_width_m long show no more (possible_hole_width_m * camera_height_m / range_m).
float deep_below_m(const NegativeConfig& config, float camera_height_m, float range_m);

/// \brief One hazard region of a frame, before validation.
struct NegativeCandidate {
  GroundBox box;
  Eigen::Vector3f lo, hi;  ///< camera-axis box of the crossing points P'
  float nearest_m = 0;     ///< distance from the camera to the nearest P'
  /// Deep (min_region_cells cells deeper than below_m), or only possible: under the plane by more
  /// than possible_below_m where a hole could not show below_m (possible_from_m).
  bool deep = true;
  bool deep_below = true;  ///< ... with min_region_cells cells deeper than below_m itself
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  std::vector<cv::Point2i> pixels;   ///< sampled pixels (top-left of their pixel_step block)
  std::vector<Eigen::Vector3f> pts;  ///< their P' (only for the deep ones)
};

/// The candidates of one frame (no tracking): samples of the disparity more than below_m under the
/// plane, their crossings binned on the ground, connected regions with enough cells in the VOI.
std::vector<NegativeCandidate> find_negative_candidates(const cv::Mat& disparity,
                                                        const pipeline::RectifiedGeometry& g,
                                                        const GroundModel& ground,
                                                        const NegativeConfig& config, const SceneVolume& voi);

class NegativeDetector {
 public:
  NegativeDetector(const NegativeConfig& config, const SceneVolume& voi) : config_(config), voi_(voi) {}
  NegativeResult process(const FrameContext& ctx, IdAllocator& ids);

 private:
  struct Track {
    Eigen::Vector3f corners[4];  ///< the ground box's corners, camera frame of the last frame
    /// The crossing points P' of the hazard (camera frame of the last frame): the last sighting's
    /// and those of earlier ones that have since left the image (the part of a hole under its
    /// bottom edge, which the wearer is about to step into).
    std::vector<Eigen::Vector3f> pts;
    /// Frames seen deeper than below_m with their near rim nearer than possible_from_m (a
    /// sighting that counts across gaps)
    int near_deep_hits = 0;
    int run = 0;        ///< frames seen in a row, up to the last
    int run_deep = 0;   ///< ... deeper than below_m in this many of them
    int run_range = 0;  ///< ... deep for their range (deep_below_m) in this many
    int missed = 0;     ///< consecutive frames unseen while in view
    int leaving = 0;    ///< consecutive frames unseen while leaving the view
    int id = 0;         ///< 0 until confirmed
  };
  /// Moves the tracks into this frame.
  void predict(const FrameContext& ctx);
  /// Adds a confirmed track the candidates missed this frame to `out`: its points moved by the
  /// camera's motion; as an object when enough of them are in the image.
  void report_unseen(const Track& track, const FrameContext& ctx, NegativeResult& out) const;

  NegativeConfig config_;
  SceneVolume voi_;
  std::vector<Track> tracks_;
};

}  // namespace sov::segmentation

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
// up along the edge.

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
  /// Input-size pixels of the confirmed hazards with their object id (for the label image).
  std::vector<std::pair<cv::Point2i, int>> pixels;
};

/// \brief A box on the ground in the heading frame: forward and lateral (m) from the foot point.
struct GroundBox {
  float f0 = 0, f1 = 0, l0 = 0, l1 = 0;
  /// Gap between two boxes (0 when they overlap), the larger of the two axes' gaps.
  float gap(const GroundBox& o) const;
};

/// \brief One hazard region of a frame, before validation.
struct NegativeCandidate {
  GroundBox box;
  Eigen::Vector3f lo, hi;  ///< camera-axis box of the crossing points P'
  float nearest_m = 0;     ///< distance from the camera to the nearest P'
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
    int hits = 0;                ///< frames seen
    int missed = 0;              ///< consecutive frames unseen
    int id = 0;                  ///< 0 until confirmed
  };
  /// Moves the tracks into this frame and ages those not seen for too long.
  void predict(const FrameContext& ctx);

  NegativeConfig config_;
  SceneVolume voi_;
  std::vector<Track> tracks_;
};

}  // namespace sov::segmentation

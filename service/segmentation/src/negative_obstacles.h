#pragma once
// Negative obstacles (holes, potholes, missing covers, drop-offs, stairs going down): the pixels of
// the current disparity whose 3-D point lies more than `below_m` under the ground plane, placed on
// the ground where their line of sight crosses it (over the hole), grouped in a bird's-eye grid and
// validated by tracking over several frames before they are reported.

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

class NegativeDetector {
 public:
  NegativeDetector(const NegativeConfig& config, const SceneVolume& voi) : config_(config), voi_(voi) {}
  NegativeResult process(const FrameContext& ctx, IdAllocator& ids);

 private:
  NegativeConfig config_;
  SceneVolume voi_;
};

}  // namespace sov::segmentation

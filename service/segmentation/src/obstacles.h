#pragma once
// Obstacles from the U-disparity histogram of the non-ground confident and dynamic points (the
// paper's section 3.3): occupancy, dilation and erosion, connected components, merging of regions
// close in all three directions, identifiers transferred to the points and refined over the
// superpixels, object properties and classes (wall, head height, dynamic), identifiers kept
// across frames through the labels the points carried in the previous frame.

#include <vector>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

struct ObstacleResult {
  std::vector<scene::SceneObject> objects;  ///< class obstacle or wall
  std::vector<int> point_object;            ///< per point of ctx.points: object id, 0 none
};

class ObstacleSegmenter {
 public:
  ObstacleSegmenter(const ObstacleConfig& config, const SceneVolume& voi) : config_(config), voi_(voi) {}
  ObstacleResult process(const FrameContext& ctx, IdAllocator& ids);

 private:
  ObstacleConfig config_;
  SceneVolume voi_;
};

}  // namespace sov::segmentation

#include "obstacles.h"

namespace sov::segmentation {

ObstacleResult ObstacleSegmenter::process(const FrameContext& ctx, IdAllocator& /*ids*/) {
  ObstacleResult out;
  out.point_object.assign(ctx.points ? ctx.points->size() : 0, 0);
  return out;  // TODO(obstacles helper): the U-disparity segmentation
}

}  // namespace sov::segmentation

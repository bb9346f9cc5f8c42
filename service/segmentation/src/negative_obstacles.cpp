#include "negative_obstacles.h"

namespace sov::segmentation {

NegativeResult NegativeDetector::process(const FrameContext& /*ctx*/, IdAllocator& /*ids*/) {
  return {};  // TODO(negatives helper)
}

}  // namespace sov::segmentation

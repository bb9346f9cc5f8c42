#include "free_space.h"

namespace sov::segmentation {

std::optional<scene::FreeSpace> find_free_space(const FrameContext& /*ctx*/,
                                                const std::vector<int>& /*point_object*/,
                                                const NegativeResult& /*negatives*/,
                                                const FreeSpaceConfig& /*config*/,
                                                const SceneVolume& /*voi*/) {
  return std::nullopt;  // TODO(free-space helper)
}

}  // namespace sov::segmentation

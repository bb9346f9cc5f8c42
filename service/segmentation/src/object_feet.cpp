#include "object_feet.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sov/scene/labels.h"

namespace sov::segmentation {

void extend_obstacle_feet(cv::Mat& labels, const cv::Mat& disparity, std::vector<scene::SceneObject>& objects,
                          float tolerance_px) {
  if (labels.empty() || disparity.size() != labels.size() || disparity.type() != CV_32FC1) return;
  // Label -> index in objects for the standing obstacles, -1 for every other label.
  std::vector<std::int32_t> standing(65536, -1);
  bool any = false;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const int id = objects[k].id;
    if (objects[k].object_class != scene::ObjectClass::kNegative && !objects[k].head_height && id > 0 &&
        id <= scene::kMaxObjectLabel) {
      standing[static_cast<std::size_t>(id)] = static_cast<std::int32_t>(k), any = true;
    }
  }
  if (!any) return;
  const int w = labels.cols;
  std::vector<std::uint16_t> carry_id(static_cast<std::size_t>(w), 0);
  std::vector<float> carry_disp(static_cast<std::size_t>(w), 0.0f);
  std::vector<int> lowest(objects.size(), -1);
  for (int v = 0; v < labels.rows; ++v) {
    auto* lrow = labels.ptr<std::uint16_t>(v);
    const float* drow = disparity.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::uint16_t l = lrow[u];
      const auto cu = static_cast<std::size_t>(u);
      if (l != scene::kLabelNone && l != scene::kLabelGround) {
        if (standing[l] < 0) {
          carry_id[cu] = 0;
        } else if (drow[u] > 0) {
          carry_id[cu] = l, carry_disp[cu] = drow[u];
        }
        continue;
      }
      if (carry_id[cu] == 0) continue;
      if (l == scene::kLabelGround && drow[u] > 0 && std::abs(drow[u] - carry_disp[cu]) <= tolerance_px) {
        lrow[u] = carry_id[cu];
        const auto k = static_cast<std::size_t>(standing[carry_id[cu]]);
        lowest[k] = std::max(lowest[k], v);
      } else {
        carry_id[cu] = 0;
      }
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (lowest[k] >= 0) objects[k].bbox[3] = std::max(objects[k].bbox[3], static_cast<double>(lowest[k] + 1));
  }
}

}  // namespace sov::segmentation

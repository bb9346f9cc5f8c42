#include "object_feet.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "parallel_chunks.h"
#include "sov/scene/labels.h"

namespace sov::segmentation {
namespace {

constexpr int kMinColumnsPerStripe = 160;  // a stripe: at least this many columns (parallel_chunks.h)

}  // namespace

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
  // Each column carries its own foot down the rows: stripes of columns run in parallel, each with
  // its own lowest row of every object, joined by the maximum.
  const int w = labels.cols;
  std::vector<std::uint16_t> carry_id(static_cast<std::size_t>(w), 0);
  std::vector<float> carry_disp(static_cast<std::size_t>(w), 0.0f);
  const Chunks stripes(w, kMinColumnsPerStripe);
  std::vector<int> stripe_lowest(static_cast<std::size_t>(stripes.count) * objects.size(), -1);
  parallel_chunks(stripes, [&](int stripe, int u_begin, int u_end) {
    int* lowest = stripe_lowest.data() + static_cast<std::size_t>(stripe) * objects.size();
    for (int v = 0; v < labels.rows; ++v) {
      auto* lrow = labels.ptr<std::uint16_t>(v);
      const float* drow = disparity.ptr<float>(v);
      // A stripe's row with no object's pixel and no foot carried into it changes nothing (most
      // rows of most stripes): one vectorised test skips it. (l + 1) >> 1 in 16 bits is 0 for
      // kLabelNone and kLabelGround only. (Blocks of 32 columns instead cost more than they skip.)
      std::uint16_t busy = 0;
      for (int u = u_begin; u < u_end; ++u) {
        busy |= static_cast<std::uint16_t>(
            carry_id[static_cast<std::size_t>(u)] |
            static_cast<std::uint16_t>(static_cast<std::uint16_t>(lrow[u] + 1) >> 1));
      }
      if (busy == 0) continue;
      for (int u = u_begin; u < u_end; ++u) {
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
  });
  std::vector<int> lowest(objects.size(), -1);
  for (int stripe = 0; stripe < stripes.count; ++stripe) {
    for (std::size_t k = 0; k < objects.size(); ++k) {
      lowest[k] = std::max(lowest[k], stripe_lowest[static_cast<std::size_t>(stripe) * objects.size() + k]);
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (lowest[k] >= 0) objects[k].bbox[3] = std::max(objects[k].bbox[3], static_cast<double>(lowest[k] + 1));
  }
}

}  // namespace sov::segmentation

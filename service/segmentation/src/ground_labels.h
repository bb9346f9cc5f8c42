#pragma once
// The ground points of a frame: every point within inlier_m of the plane, then the ground grown
// over the superpixels voted ground (the plane's inliers and the points that were ground in the
// previous frame vote), and the label image's ground pixels.

#include <vector>

#include <opencv2/core.hpp>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// Fills ctx.height, ctx.is_ground and ctx.in_voi for ctx.points; returns the superpixels voted
/// ground (per superpixel 1/0; empty without superpixels or ground).
std::vector<std::uint8_t> label_ground_points(FrameContext& ctx, const GroundConfig& config,
                                              const SceneVolume& voi);

/// Writes kLabelGround into `labels` (CV_16U, input size) on the ground points' pixels and on the
/// pixels of ground superpixels whose current disparity lies within grow_max_m of the plane.
void paint_ground(const FrameContext& ctx, const std::vector<std::uint8_t>& ground_superpixels,
                  const GroundConfig& config, cv::Mat& labels);

/// Writes `label` on the input-size block a model point stands for (`scale` px square around
/// `pixel`, the point's projection).
inline void paint_point(cv::Mat& labels, const cv::Point2i& pixel, int scale, std::uint16_t label) {
  const int u0 = std::max(0, pixel.x - scale / 2), v0 = std::max(0, pixel.y - scale / 2);
  const int u1 = std::min(labels.cols - 1, pixel.x + (scale - 1) / 2),
            v1 = std::min(labels.rows - 1, pixel.y + (scale - 1) / 2);
  for (int v = v0; v <= v1; ++v) {
    auto* row = labels.ptr<std::uint16_t>(v);
    for (int u = u0; u <= u1; ++u) row[u] = label;
  }
}

}  // namespace sov::segmentation

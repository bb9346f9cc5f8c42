#pragma once
// The ground points of a frame: every point within inlier_m of the plane, then the ground grown
// over the superpixels voted ground (the plane's inliers and the points that were ground in the
// previous frame vote), and the label image's ground pixels.

#include <vector>

#include <opencv2/core.hpp>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// What label_ground_points decided of each superpixel.
enum SuperpixelVerdict : std::uint8_t {
  kSuperpixelOther = 0,
  kSuperpixelGround = 1,  ///< voted ground: its pixels near the plane are painted ground
  kSuperpixelLower = 2,   ///< a lower surface (GroundConfig::lower_surface_m): none of it is ground
};

/// \brief label_ground_points' per-superpixel histograms (one set a chunk, some 100 kB each at
/// 1280x720), kept from frame to frame by the stage: their pages are then the last frame's, not
/// new memory that page-faults at its first touch. Only their memory is kept: every frame rewrites
/// them.
struct GroundLabelBuffers {
  std::vector<int> votes, counts, samples, below;
  std::vector<int> sp_column;  ///< each image column's superpixel column
};

/// Fills ctx.height, ctx.is_ground and ctx.in_voi for ctx.points; returns each superpixel's
/// SuperpixelVerdict (empty without superpixels or ground). A lower surface's points stay ground
/// for the obstacles (they are no obstacle), but are not painted ground. `buffers`: kept memory
/// for the pass (none: its own).
std::vector<std::uint8_t> label_ground_points(FrameContext& ctx, const GroundConfig& config,
                                              const SceneVolume& voi, GroundLabelBuffers* buffers = nullptr);

/// \brief The label image's ground band (GroundConfig::label_above_m ... label_below_px) of a
/// frame: fixed margins widened by a disparity error's height error at the point's range.
class LabelBand {
 public:
  LabelBand(const GroundConfig& config, double camera_height_m, const pipeline::RectifiedGeometry& g)
      : above_(config.label_above_m),
        below_(config.label_below_m),
        above_per_m_(static_cast<float>(config.label_above_px * camera_height_m / (g.f_px * g.baseline_m))),
        below_per_m_(static_cast<float>(config.label_below_px * camera_height_m / (g.f_px * g.baseline_m))) {}
  /// Whether a point `height_m` above the plane at camera z `z_m` is in the band.
  bool contains(float height_m, float z_m) const {
    return height_m <= above_ + above_per_m_ * z_m && height_m >= -(below_ + below_per_m_ * z_m);
  }

 private:
  float above_, below_, above_per_m_, below_per_m_;
};

/// Writes kLabelGround into `labels` (CV_16U, input size) on the ground points' pixels outside
/// lower-surface superpixels and on the pixels of ground superpixels whose current disparity lies
/// within grow_max_m of the plane.
/// `loose` (CV_8U, input size) gets 1 on those of them outside the label band (in_label_band):
/// the obstacles' feet walk over them (object_feet.h), then drop_loose_ground unlabels the rest.
/// (`loose` keeps its memory when it already has labels' size.)
void paint_ground(const FrameContext& ctx, const std::vector<std::uint8_t>& ground_superpixels,
                  const GroundConfig& config, cv::Mat& labels, cv::Mat& loose);

/// Sets the pixels of `labels` that are still ground and `loose` to kLabelNone.
void drop_loose_ground(cv::Mat& labels, const cv::Mat& loose);

/// Writes `label` on the input-size block a model point stands for (`scale` px square around
/// `pixel`, the point's projection); T is the image's element type (std::uint16_t for labels).
template <typename T = std::uint16_t>
inline void paint_point(cv::Mat& labels, const cv::Point2i& pixel, int scale, T label) {
  if (scale == 2 && pixel.x >= 1 && pixel.y >= 1 && pixel.x < labels.cols && pixel.y < labels.rows) {
    // The model's 2x2 block inside the image, the common case, written directly: the general
    // loop below becomes a call to memset for each of its two rows of two pixels.
    T* above = labels.ptr<T>(pixel.y - 1);
    T* row = labels.ptr<T>(pixel.y);
    above[pixel.x - 1] = above[pixel.x] = row[pixel.x - 1] = row[pixel.x] = label;
    return;
  }
  const int u0 = std::max(0, pixel.x - scale / 2), v0 = std::max(0, pixel.y - scale / 2);
  const int u1 = std::min(labels.cols - 1, pixel.x + (scale - 1) / 2),
            v1 = std::min(labels.rows - 1, pixel.y + (scale - 1) / 2);
  for (int v = v0; v <= v1; ++v) {
    T* row = labels.ptr<T>(v);
    for (int u = u0; u <= u1; ++u) row[u] = label;
  }
}

}  // namespace sov::segmentation

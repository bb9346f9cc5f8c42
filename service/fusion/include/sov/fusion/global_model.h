#pragma once
// \brief The global point model, kept in the current camera frame. Each frame it is moved by the
// motion estimate and re-projected into the new image (the fusion map: which model point falls on
// which pixel, nearest first, at most one a pixel); then measurements are merged into the points
// they agree with, new points are added, and the soft reset drops what is outside the volume of
// interest, unconfirmed in time, or dynamic and not re-measured. Memory is fixed by the image size.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sov/common/result.h"
#include "sov/fusion/fusion_config.h"
#include "sov/fusion/fusion_stages.h"

namespace sov::fusion {

/// \brief One model point.
struct ModelPoint {
  Eigen::Vector3f p_cam;            ///< current camera frame, metres
  Eigen::Vector2f uv_prev{-1, -1};  ///< its projection in the previous frame's image (px)
  float grey = 0;                   ///< mean grey level of the fused measurements
  float z_created = 0;              ///< depth when it was created: its footprint is z_created / f
  std::uint16_t confidence = 0;     ///< frames tracked (fused measurements)
  std::uint16_t age = 0;            ///< frames since it was created
  std::uint16_t unseen = 0;         ///< consecutive frames off the fusion map
  std::uint8_t misses = 0;          ///< consecutive frames it did not explain its pixel's measurement
  std::uint8_t dynamic = 0;         ///< marked dynamic
  std::uint8_t measured = 0;        ///< fused with (or created from) a measurement this frame
  std::uint8_t drop = 0;    ///< to be removed (contradicted by a measurement outside the VOI, soft reset)
  std::uint8_t on_map = 0;  ///< the fusion map associates it with a pixel this frame
  std::uint8_t fresh = 0;   ///< created this frame (it does not age until the next one)
};

/// \brief Counters of the last frame, for tests and diagnostics.
struct ModelFrameStats {
  std::size_t merged = 0, added = 0, replaced = 0, kept_against_outlier = 0, rejected_full = 0;
  std::size_t dropped_voi = 0, dropped_unconfirmed = 0, dropped_dynamic = 0, dropped_hidden = 0,
              dropped_unseen = 0;
  std::size_t conflicts_near = 0;  ///< conflicts within the merge distance: the colour disagreed
  bool reset = false;
};

/// \brief How a pixel's measurement relates to the model point on that pixel.
enum class Association : std::uint8_t {
  kNoMeasurement = 0,  ///< no disparity (or nearer than min_depth_m)
  kNoPoint,            ///< a measurement, and no model point on the pixel
  kFuse,               ///< within the merge distance and the colour agrees: merge
  kSeenThrough,        ///< the measurement lies more than the merge distance behind the point
  kConflict,           ///< anything else: the point does not explain the measurement
};

/// \brief Nearest pixel of an image coordinate (negative for anything left of / above -0.5).
inline int round_px(float x) {
  return static_cast<int>(x + 0.5f) - (x < -0.5f ? 1 : 0);
}

/// \brief A measurement of the current frame: the 3-D point of a pixel with a disparity.
struct Measurement {
  Eigen::Vector3f p_cam;
  bool valid = false;
};

class GlobalModel {
 public:
  explicit GlobalModel(const FusionConfig& config);

  /// \brief Checks the input, moves the model into this frame (or resets it when the motion is not
  /// trusted) and builds the fusion map. Runs once per frame; a second call for the same frame
  /// only re-checks the input.
  Status predict(const FusionInput& in);
  /// \brief Merges the frame's measurements; `dynamic` (CV_8U, may be empty) marks the pixels of
  /// dynamic superpixels. predict() must have run on this frame.
  Result<FusedFrame> fuse(const FusionInput& in, const cv::Mat& dynamic);

  /// \brief The measurement of model pixel (u, v) from a disparity d (px at model size); invalid
  /// without disparity or nearer than min_depth_m.
  Measurement measurement(int u, int v, float d) const {
    if (!(d > 0)) return {};
    const float z = fb_ / d;
    if (z < config_.min_depth_m) return {};
    return {Eigen::Vector3f((static_cast<float>(u) - cx_) * z * inv_f_,
                            (static_cast<float>(v) - cy_) * z * inv_f_, z),
            true};
  }
  /// \brief Compares the measurement m on pixel (u, v) with the model point there (the pixel must
  /// have one): 3-D distance, and the colour difference map.
  Association associate(int u, int v, int idx, const Eigen::Vector3f& m) const {
    const ModelPoint& p = points_[static_cast<std::size_t>(idx)];
    const float tol = merge_tolerance_m(m.z());
    if (m.z() > p.p_cam.z() + tol) return Association::kSeenThrough;
    const bool near = (p.p_cam - m).squaredNorm() < tol * tol;
    return near && colour_diff_.at<float>(v, u) < config_.merge_grey_levels ? Association::kFuse
                                                                            : Association::kConflict;
  }
  /// \brief The merge distance at depth z: merge_distance_m, or merge_disparity_px of disparity
  /// where that is more (far away).
  float merge_tolerance_m(float z) const {
    // merge_disparity_px is in input pixels: f*b at input size is fb_ * scale_.
    return std::max(config_.merge_distance_m,
                    z * z * config_.merge_disparity_px / (fb_ * static_cast<float>(scale_)));
  }

  const FusionConfig& config() const { return config_; }
  /// The model's images (fusion map, colour difference, associations, the grey and disparity it
  /// measures from) are at the input size divided by this: model pixel (u, v) is the input block
  /// whose top-left pixel is (u, v) * downscale().
  int downscale() const { return scale_; }
  /// The size of the model's images after predict().
  cv::Size model_size() const { return size_; }
  /// CV_32F after predict(), model size: on pixels with a model point, the grey-level difference
  /// between the current image and the previous one remapped through the flow the model predicts
  /// (the point's pixel in the previous image); where that pixel is unknown, against the point's
  /// own grey.
  const cv::Mat& colour_diff() const { return colour_diff_; }
  /// CV_8U after predict(), model size: the Association of every pixel.
  const cv::Mat& associations() const { return assoc_; }
  const std::vector<ModelPoint>& points() const { return points_; }
  std::size_t capacity() const { return capacity_; }
  /// CV_32S, model size: index of the model point on each pixel after predict(), -1 none.
  const cv::Mat& fusion_map() const { return fusion_map_; }
  /// The previous frame's grey image at model size (empty before the second frame or after a reset).
  const cv::Mat& previous_grey() const { return prev_grey_; }
  /// T_curr_prev of the frame predicted last (identity after a reset).
  const Eigen::Matrix4f& T_curr_prev() const { return T_curr_prev_; }
  const ModelFrameStats& last_stats() const { return stats_; }
  std::uint64_t resets() const { return resets_; }

 private:
  void clear();
  /// Reduces the frame's grey and disparity to the model size (grey_ and disp_).
  void reduce_inputs(const cv::Mat& grey, const cv::Mat& disparity);
  void build_fusion_map();
  void associate_pixels(const cv::Mat& grey, const cv::Mat& disparity);

  FusionConfig config_;
  std::vector<ModelPoint> points_;
  std::vector<ModelPoint> next_;  ///< the survivors of a frame, in pixel order, then swapped in
  std::size_t capacity_ = 0;
  cv::Mat fusion_map_, zbuf_, prev_grey_, colour_diff_, assoc_;
  cv::Mat splat_;        ///< the confident points drawn at model size, before the fused depth
  cv::Mat depth_out_;    ///< the last fused depth handed out, reused once its consumer dropped it
  cv::Mat grey_, disp_;  ///< this frame's grey and disparity (px at model size) at model size
  /// Intrinsics at model size (a model pixel's centre is its block's centre), and f*b at model size
  /// (z = fb_ / d for a disparity d in model pixels).
  float fx_ = 1, inv_f_ = 1, cx_ = 0, cy_ = 0, fb_ = 0;
  int scale_ = 1;
  cv::Size size_, input_size_;
  Eigen::Matrix4f T_curr_prev_ = Eigen::Matrix4f::Identity();
  bool predicted_ = false;
  TimestampNs predicted_t_ = 0;
  std::int64_t predicted_index_ = -1;
  ModelFrameStats stats_;
  std::uint64_t resets_ = 0;
};

/// \brief An image of this size and type for a stage's output: `keep` itself when the last one
/// handed out has been released by its consumer (no allocation), else a new one kept in `keep`.
/// Its pixels are not initialised.
cv::Mat reuse_output(cv::Mat& keep, cv::Size size, int type);

/// \brief Checks a FusionInput: frame and disparity present, grey CV_8UC1, disparity CV_32FC1 of
/// the same size as the geometry, a positive focal length and baseline.
Status validate_input(const FusionInput& in);

}  // namespace sov::fusion

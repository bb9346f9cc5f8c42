#pragma once
// \brief Metrics of the fused depth and of the dynamic-object masks against per-pixel ground truth.

#include <opencv2/core.hpp>

namespace sov::eval {

/// \brief A box in the camera frame (x right, y down, z forward, metres).
struct CameraBox {
  float x_min = -2.5f, x_max = 2.5f;
  float y_min = -2.0f, y_max = 3.6f;
  float z_min = 0.0f, z_max = 5.0f;
};

/// \brief CV_8U mask (255) of the pixels whose true depth (CV_32F metres, 0 none) back-projects
/// into the box, with the pinhole intrinsics f, cx, cy.
cv::Mat box_mask(const cv::Mat& gt_depth_m, double f_px, double cx, double cy, const CameraBox& box);

/// \brief Mean relative depth deviation |z - z_gt| / z_gt and coverage over a set of pixels.
struct DepthDeviation {
  long long pixels = 0;     ///< ground-truth pixels considered
  long long covered = 0;    ///< of them, with an estimate
  double sum_relative = 0;  ///< sum of |z - z_gt| / z_gt over covered pixels
  double mean() const { return covered ? sum_relative / static_cast<double>(covered) : 0.0; }
  double coverage() const {
    return pixels ? static_cast<double>(covered) / static_cast<double>(pixels) : 0.0;
  }
  void add(const DepthDeviation& o) {
    pixels += o.pixels;
    covered += o.covered;
    sum_relative += o.sum_relative;
  }
};

/// \brief Deviation of est_depth_m (CV_32F metres, <= 0 none) from gt_depth_m (CV_32F metres,
/// <= 0 none) over the pixels of mask (CV_8U, non-zero) that have a true depth.
DepthDeviation depth_deviation(const cv::Mat& gt_depth_m, const cv::Mat& est_depth_m, const cv::Mat& mask);

/// \brief Depth z = f*b/d from a disparity map (CV_32F px, <= 0 none); 0 where there is none.
cv::Mat depth_from_disparity(const cv::Mat& disparity, double f_px, double baseline_m);

/// \brief Recall of a dynamic mask on the truly dynamic pixels and its false-positive rate on the
/// static ones.
struct DynamicScore {
  long long dynamic_pixels = 0, dynamic_marked = 0;
  long long static_pixels = 0, static_marked = 0;
  double recall() const {
    return dynamic_pixels ? static_cast<double>(dynamic_marked) / static_cast<double>(dynamic_pixels) : 0.0;
  }
  double false_positive_rate() const {
    return static_pixels ? static_cast<double>(static_marked) / static_cast<double>(static_pixels) : 0.0;
  }
  void add(const DynamicScore& o) {
    dynamic_pixels += o.dynamic_pixels;
    dynamic_marked += o.dynamic_marked;
    static_pixels += o.static_pixels;
    static_marked += o.static_marked;
  }
};

/// \brief Scores `marked` (CV_8U, non-zero = dynamic) against `truth` (CV_8U, non-zero = dynamic)
/// over the pixels of mask (CV_8U, non-zero). All three of one size.
DynamicScore dynamic_score(const cv::Mat& truth, const cv::Mat& marked, const cv::Mat& mask);

}  // namespace sov::eval

#pragma once
// \brief Disparity error metrics as the KITTI stereo devkit computes them.

#include <opencv2/core.hpp>

namespace sov::eval {

/// \brief Fills invalid pixels (<= 0) as the KITTI devkit's interpolateBackground() does: each gap
/// in a row takes the smaller (background) of its two bordering disparities, then rows and columns
/// are extrapolated from the nearest valid pixel. CV_32FC1 in and out.
cv::Mat interpolate_background(const cv::Mat& disparity);

struct DisparityScore {
  long long gt_pixels = 0;    ///< pixels with ground truth
  long long bad_pixels = 0;   ///< D1 outliers: error > 3 px and > 5 % of the true disparity
  long long est_pixels = 0;   ///< gt pixels where the estimate (before filling) was valid
  double mean_abs_error = 0;  ///< end-point error over gt pixels, after filling
  double d1() const {
    return gt_pixels ? static_cast<double>(bad_pixels) / static_cast<double>(gt_pixels) : 0.0;
  }
  double density() const {
    return gt_pixels ? static_cast<double>(est_pixels) / static_cast<double>(gt_pixels) : 0.0;
  }
};

/// \brief KITTI D1-all of an estimate against ground truth; both CV_32FC1 in pixels, <= 0 invalid.
/// The estimate is filled by interpolate_background() first, as the devkit does.
DisparityScore score_disparity(const cv::Mat& gt, const cv::Mat& estimate);

/// uint16 (disparity * 256, 0 invalid) to float pixels.
cv::Mat decode_disparity_u16(const cv::Mat& u16);

}  // namespace sov::eval

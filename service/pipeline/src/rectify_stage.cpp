#include "sov/pipeline/rectify_stage.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace sov::pipeline {
namespace {

cv::Mat to_grey(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

RectifyStage::RectifyStage(const recording::StereoCalibration& calib, double budget_ms)
    : Stage("rectify", budget_ms), identity_(calib.rectified) {
  geometry_.size = calib.image_size();
  if (identity_) {
    geometry_.f_px = calib.K0(0, 0);
    geometry_.cx = calib.K0(0, 2);
    geometry_.cy = calib.K0(1, 2);
    geometry_.baseline_m = calib.baseline_m();
    return;
  }
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(calib.K0), calib.D0, cv::Mat(calib.K1), calib.D1, calib.image_size(),
                    cv::Mat(calib.R), cv::Mat(calib.T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                    /*alpha=*/0);
  cv::initUndistortRectifyMap(cv::Mat(calib.K0), calib.D0, R1, P1, calib.image_size(), CV_32FC1, map0x_,
                              map0y_);
  cv::initUndistortRectifyMap(cv::Mat(calib.K1), calib.D1, R2, P2, calib.image_size(), CV_32FC1, map1x_,
                              map1y_);
  geometry_.f_px = P1.at<double>(0, 0);
  geometry_.cx = P1.at<double>(0, 2);
  geometry_.cy = P1.at<double>(1, 2);
  geometry_.baseline_m = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
}

Result<RectifiedFrame> RectifyStage::process(const StereoFrame& in) {
  if (in.left.empty() || in.right.empty() || in.left.size() != geometry_.size ||
      in.right.size() != geometry_.size) {
    return make_error(ErrorCode::kInvalidInput, "rectify: frame size differs from the calibration");
  }
  RectifiedFrame out;
  out.t = in.t;
  out.index = in.index;
  out.geometry = geometry_;
  if (identity_) {
    out.left = in.left;
  } else {
    cv::Mat right;
    cv::remap(in.left, out.left, map0x_, map0y_, cv::INTER_LINEAR);
    cv::remap(in.right, right, map1x_, map1y_, cv::INTER_LINEAR);
    out.left_grey = to_grey(out.left);
    out.right_grey = to_grey(right);
    return out;
  }
  out.left_grey = to_grey(in.left);
  out.right_grey = to_grey(in.right);
  return out;
}

}  // namespace sov::pipeline

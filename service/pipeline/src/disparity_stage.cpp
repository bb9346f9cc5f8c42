#include "sov/pipeline/disparity_stage.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace sov::pipeline {

namespace {

int round_num_disparities(int n) {
  return std::clamp((n + 15) / 16 * 16, 16, 1024);
}

}  // namespace

DisparityStage::DisparityStage(const DisparityConfig& c, double budget_ms)
    : Stage("disparity", budget_ms),
      num_disparities_(round_num_disparities(c.num_disparities)),
      pad_(c.pad_left_border) {
  const int bs = c.block_size | 1;
  sgbm_ = cv::StereoSGBM::create(/*minDisparity=*/0, num_disparities_, bs,
                                 /*P1=*/8 * bs * bs, /*P2=*/32 * bs * bs, c.disp12_max_diff, c.pre_filter_cap,
                                 c.uniqueness_ratio, c.speckle_window, c.speckle_range,
                                 c.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
}

Result<DisparityFrame> DisparityStage::process(const RectifiedFrame& in) {
  if (in.left_grey.empty() || in.right_grey.empty()) {
    return make_error(ErrorCode::kInvalidInput, "disparity: missing grey images");
  }
  try {
    if (pad_) {
      cv::copyMakeBorder(in.left_grey, padded_left_, 0, 0, num_disparities_, 0, cv::BORDER_REPLICATE);
      cv::copyMakeBorder(in.right_grey, padded_right_, 0, 0, num_disparities_, 0, cv::BORDER_REPLICATE);
      sgbm_->compute(padded_left_, padded_right_, raw_);
      raw_ = raw_.colRange(num_disparities_, raw_.cols);
    } else {
      sgbm_->compute(in.left_grey, in.right_grey, raw_);
    }
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kInternal, "disparity: " + e.err);
  }
  DisparityFrame out;
  out.t = in.t;
  out.index = in.index;
  out.geometry = in.geometry;
  // SGBM gives fixed point with 4 fractional bits; invalid pixels are (minDisparity - 1) * 16.
  raw_.convertTo(out.disparity, CV_32F, 1.0 / 16.0);
  cv::threshold(out.disparity, out.disparity, 0.0, 0.0, cv::THRESH_TOZERO);
  return out;
}

cv::Mat encode_disparity_u16(const cv::Mat& disparity_f32) {
  cv::Mat out;
  // Saturating conversion: values above 255.99 px clip, <= 0 stays 0 (no disparity).
  disparity_f32.convertTo(out, CV_16U, 256.0);
  return out;
}

}  // namespace sov::pipeline

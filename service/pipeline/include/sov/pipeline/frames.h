#pragma once
// \brief The typed messages that flow between the pipeline's stages.

#include <cstdint>

#include <opencv2/core.hpp>

#include "sov/common/time.h"

namespace sov::pipeline {

/// \brief A captured (or replayed) stereo pair, as the camera delivered it.
struct StereoFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  cv::Mat left;   ///< 8-bit grey or BGR
  cv::Mat right;  ///< 8-bit grey or BGR
};

/// \brief The pinhole geometry of the rectified pair: X = (u - cx) * z / f, z = f * b / d.
struct RectifiedGeometry {
  double f_px = 0;
  double cx = 0;
  double cy = 0;
  double baseline_m = 0;
  cv::Size size;
};

/// \brief A rectified pair: row-aligned, distortion-free images.
struct RectifiedFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  cv::Mat left;        ///< as captured (grey or BGR), rectified
  cv::Mat left_grey;   ///< CV_8UC1
  cv::Mat right_grey;  ///< CV_8UC1
  RectifiedGeometry geometry;
};

/// \brief A dense disparity map of the left rectified image, in pixels (CV_32FC1); values <= 0 mean
/// no disparity.
struct DisparityFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  cv::Mat disparity;
  RectifiedGeometry geometry;
};

}  // namespace sov::pipeline

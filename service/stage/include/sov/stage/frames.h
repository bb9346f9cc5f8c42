#pragma once
// \brief The typed messages that flow between the pipeline's stages (namespace sov::pipeline: the
// pipeline's shared vocabulary; service/pipeline composes the stages).

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/common/time.h"
#include "sov/recording/recording.h"

namespace sov::pipeline {

/// \brief A captured (or replayed) stereo pair, as the camera delivered it.
struct StereoFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  cv::Mat left;   ///< 8-bit grey or BGR
  cv::Mat right;  ///< 8-bit grey or BGR
  /// IMU samples (IMU frame) with previous frame's t < sample t <= t, in time order; empty when the
  /// rig has no IMU.
  std::vector<recording::ImuSample> imu;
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

/// \brief Where a motion estimate came from.
enum class MotionSource {
  kNone,       ///< no estimate (first frame, or every source failed): identity, confidence 0
  kVision,     ///< stereo visual odometry alone
  kVisionImu,  ///< visual odometry with the gyro as rotation prior
  kImu,        ///< the gyro alone (fast head turn, blur, no texture): rotation only
};

/// \brief The camera's motion between the previous frame and this one.
struct MotionEstimate {
  TimestampNs t = 0;
  std::int64_t index = 0;
  /// X_curr = T_curr_prev * X_prev, cam0 frames, metres.
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  /// 0..1: how far the consumers may trust it (fusion gates its association on it).
  double confidence = 0;
  MotionSource source = MotionSource::kNone;
  int features = 0;  ///< features tracked into this frame
  int inliers = 0;   ///< of the final estimate
};

}  // namespace sov::pipeline

#pragma once
// \brief The stereo rig's calibration as stored in a recording's calib.yaml (FORMATS.md).

#include <filesystem>
#include <optional>

#include <opencv2/core.hpp>

#include "sov/common/result.h"

namespace sov::recording {

/// \brief Intrinsics, distortion and extrinsics of cam0 (left) and cam1 (right).
/// X_cam1 = R * X_cam0 + T, metres. When `rectified`, D = 0, R = I and T = [-baseline, 0, 0].
struct StereoCalibration {
  int image_width = 0;
  int image_height = 0;
  cv::Matx33d K0 = cv::Matx33d::eye();
  cv::Matx33d K1 = cv::Matx33d::eye();
  cv::Mat D0 = cv::Mat::zeros(1, 5, CV_64F);  ///< 1xN, N = 4, 5 or 8 (OpenCV order)
  cv::Mat D1 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T{0, 0, 0};
  bool rectified = false;
  std::optional<cv::Matx44d> T_imu_cam0;  ///< X_imu = T_imu_cam0 * X_cam0

  /// Distance between the optical centres, metres.
  double baseline_m() const { return cv::norm(T); }
  cv::Size image_size() const { return {image_width, image_height}; }

  /// \brief A rectified rig with square pixels, the principal point and focal length shared.
  static StereoCalibration rectified_rig(int width, int height, double f_px, double cx, double cy,
                                         double baseline_m);
};

/// \brief Reads and validates calib.yaml; the error names the file, the key and, where OpenCV
/// reports one, the line.
Result<StereoCalibration> read_calibration(const std::filesystem::path& file);

/// \brief Checks the values of a calibration (sizes, positive focal lengths, rectified form).
Status validate_calibration(const StereoCalibration& calib, const std::string& where);

/// \brief Writes calib.yaml atomically.
Status write_calibration(const std::filesystem::path& file, const StereoCalibration& calib);

}  // namespace sov::recording

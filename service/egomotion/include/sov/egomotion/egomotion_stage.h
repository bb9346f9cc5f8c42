#pragma once
// \brief 6-DOF stereo egomotion (the paper's section 3.2 (2), after libviso2) with the IMU gyro as
// rotation prior and as fallback: bucketed Shi-Tomasi corners, row-constrained sub-pixel stereo matching,
// KLT tracking previous -> current with a forward-backward check, RANSAC on minimal sets of three
// points, then Gauss-Newton on the stereo reprojection error (left and right image) of the inliers
// with the integrated gyro rotation as a prior term. When vision fails (blank or blurred images, a
// fast head turn, too few inliers, high residual or disagreement with the gyro) the gyro gives the
// rotation, a constant-velocity model the translation, with a low confidence.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/common/result.h"
#include "sov/recording/recording.h"
#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::egomotion {

/// \brief Parameters of the stage; the defaults are tuned on the simulator's head-worn walks and a
/// KITTI odometry clip (car), 1280x720 and 1226x370.
struct EgomotionConfig {
  // Features.
  int bucket_px = 32;            ///< side of the square buckets features are spread over, pixels
  int features_per_bucket = 1;   ///< a bucket with fewer tracked features gets its best new corner
  double corner_quality = 1e-4;  ///< Shi-Tomasi score relative to the frame's best
  /// Absolute floor of the Shi-Tomasi score, as the rms gradient (grey levels/px, at half
  /// resolution) along the weaker axis of a 5x5 patch: a blank or blurred image yields no corners.
  double min_corner_gradient = 0.6;
  int min_feature_distance_px = 8;  ///< a new corner this close to a tracked one is dropped

  // Stereo matching (rectified: same row).
  int max_disparity_px = 192;      ///< search range 0..max, pixels (0.55 m at f = 700 px, b = 0.15 m)
  double min_disparity_px = 1.0;   ///< nearer to infinity than this: no usable depth, dropped
  int stereo_patch_radius = 4;     ///< SAD patch (2r+1)^2
  double stereo_uniqueness = 0.9;  ///< best SAD must be below this times the second best

  // Temporal tracking.
  int klt_window_px = 21;    ///< KLT window side, pixels
  int klt_levels = 3;        ///< pyramid levels above the full resolution
  double fb_check_px = 1.0;  ///< forward-backward (circular) check, pixels; <= 0: off

  // Robust estimation.
  int ransac_iterations = 100;       ///< upper bound; adaptive stop at 99.9 % confidence
  double inlier_threshold_px = 2.0;  ///< on the norm of the (u_l, v_l, u_r) reprojection error
  int gn_iterations = 10;            ///< Gauss-Newton iterations of the final refinement
  double huber_px = 1.0;             ///< Huber loss knee of the final refinement, pixels
  /// Final refinement as a two-view bundle adjustment (pose and points, both pairs' reprojection
  /// errors) instead of pose-only Gauss-Newton against the reference's triangulated points.
  bool two_view_refinement = true;
  /// libviso2's column weighting of the refinement, 1 / (|u - cx| / cx + offset): tracks far from
  /// the centre column err most under forward motion (zoom) and residual distortion; <= 0: off.
  double center_weight_offset = 0.2;
  /// Gyro prior: the integrated rotation counts like a residual of 1 px per this many radians.
  double gyro_prior_rad_per_px = 1.0e-3;

  // Acceptance of the vision estimate (otherwise the gyro fallback).
  int min_inliers = 20;
  double min_inlier_ratio = 0.25;
  double max_rms_px = 1.5;                   ///< inlier RMS reprojection error
  double max_gyro_disagreement_rad = 0.035;  ///< vision-only vs gyro rotation per frame (2 deg)
  int good_inliers = 150;                    ///< inlier count that earns full confidence

  // Gyro and fallback.
  double gyro_bias_rate = 0.1;        ///< EMA gain of the bias estimate per confident frame
  double max_gyro_bias_rad_s = 0.05;  ///< bias estimates are clamped to this, rad/s per axis
  double fallback_confidence = 0.2;   ///< confidence of a gyro-only estimate (halved every frame)
  /// Frames the last good reference is kept while vision fails, so that the first good frame
  /// after a blur or blank measures against it and corrects the fallback's guesses.
  int max_reference_age = 5;
  double min_confidence_for_model = 0.5;  ///< velocity model and bias learn only from these
};

/// \brief Checks ranges and consistency; the stage returns this error from process() too.
Status validate_config(const EgomotionConfig& config);

/// \brief What the stage needs of a frame.
struct EgomotionInput {
  const pipeline::RectifiedFrame* frame = nullptr;         ///< left_grey / right_grey, geometry
  const std::vector<recording::ImuSample>* imu = nullptr;  ///< samples in (prev t, t], may be empty
};

/// \brief Frame-to-frame camera motion T_curr_prev of cam0 with a confidence and its source.
class EgomotionStage final : public pipeline::Stage<EgomotionInput, pipeline::MotionEstimate> {
 public:
  /// T_imu_cam0 from calib.yaml (X_imu = T_imu_cam0 * X_cam0); nullopt: no IMU, vision only.
  /// Stage name "egomotion".
  EgomotionStage(const EgomotionConfig& config, std::optional<cv::Matx44d> T_imu_cam0, double budget_ms);
  ~EgomotionStage() override;

  /// The first frame gives the identity with source kNone. Errors: no frame, empty or non-8-bit
  /// grey images, image sizes that differ from each other or the geometry, a bad geometry,
  /// timestamps that do not increase, an invalid config (kInvalidInput); an OpenCV failure
  /// (kInternal, the stage starts over). A change of image size starts over with a first frame.
  Result<pipeline::MotionEstimate> process(const EgomotionInput& in) override;

  /// The current gyro bias estimate (IMU frame, rad/s); zero without an IMU.
  Eigen::Vector3d gyro_bias() const;
  /// Forgets every frame (the next one is a first frame again); the config stays.
  void reset();

 private:
  struct State;
  Result<pipeline::MotionEstimate> process_frame(const EgomotionInput& in);

  EgomotionConfig config_;
  Status config_status_;
  std::optional<Eigen::Matrix3d> R_imu_cam0_;
  std::unique_ptr<State> state_;
};

}  // namespace sov::egomotion

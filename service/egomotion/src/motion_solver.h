#pragma once
// Internal: robust stereo motion estimation, RANSAC on minimal sets of three points then
// Gauss-Newton on the stereo reprojection error (left u, v and right u), as in libviso2.

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "sov/egomotion/egomotion_stage.h"

namespace sov::egomotion::detail {

/// A point's position in the current rectified pair: left (ul, vl), right column ur (same row).
struct StereoObservation {
  double ul = 0, vl = 0, ur = 0;
};

/// The rectified pinhole pair: u = f x / z + cx, v = f y / z + cy, right u = f (x - b) / z + cx.
struct StereoCamera {
  double f = 0, cx = 0, cy = 0, b = 0;
};

/// libviso2's weight of a point by its column, 1 / (|u - cx| / cx + offset): far from the centre
/// column, tracking under forward motion (zoom) and residual distortion err most. 1 when offset <= 0.
double center_weight(const StereoObservation& o, const StereoCamera& cam, double offset);

/// Squared norm of the reprojection error of X_ref under T_curr_ref; huge behind the camera.
double reprojection_error2(const Eigen::Vector3d& X_ref, const StereoObservation& obs,
                           const StereoCamera& cam, const Eigen::Isometry3d& T_curr_ref);

/// Gauss-Newton on the points `indices`, from T, with a Huber loss of knee `huber_px`
/// (infinity: least squares), the centre_weight of each point and, when R_prior is given, the prior
/// residual log(R R_prior^T) / prior_rad_per_px. Returns the refined T_curr_ref.
Eigen::Isometry3d refine_motion(const std::vector<Eigen::Vector3d>& X_ref,
                                const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                                const std::vector<int>& indices, Eigen::Isometry3d T, int iterations,
                                double huber_px, const Eigen::Matrix3d* R_prior, double prior_rad_per_px,
                                double center_weight_offset);

/// Two-view bundle adjustment on the points `indices`: the pose and the points (in the reference
/// frame, updated in place) minimise the reprojection error in both pairs, reference (`ref_obs`)
/// and current (`obs`), with a Huber loss and the optional rotation prior. Unlike refine_motion it
/// does not take the reference's triangulated depths as exact, which biases the translation's
/// scale (errors in the variables). Returns the refined T_curr_ref.
Eigen::Isometry3d refine_two_view(std::vector<Eigen::Vector3d>& X_ref,
                                  const std::vector<StereoObservation>& ref_obs,
                                  const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                                  const std::vector<int>& indices, Eigen::Isometry3d T, int iterations,
                                  double huber_px, const Eigen::Matrix3d* R_prior, double prior_rad_per_px,
                                  double center_weight_offset);

/// Indices whose reprojection error is below the threshold under T, and their RMS error (px).
std::vector<int> find_inliers(const std::vector<Eigen::Vector3d>& X_ref,
                              const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                              const Eigen::Isometry3d& T, double threshold_px, double* rms_px);

/// RANSAC: hypotheses from minimal sets of three points refined by Gauss-Newton from T_init, and
/// T_init itself; the one with the most inliers. Empty inliers when there are fewer than 3 points.
struct RansacResult {
  Eigen::Isometry3d T_curr_ref = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;
};
RansacResult ransac_motion(const std::vector<Eigen::Vector3d>& X_ref,
                           const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                           const Eigen::Isometry3d& T_init, const EgomotionConfig& config, std::mt19937& rng);

}  // namespace sov::egomotion::detail

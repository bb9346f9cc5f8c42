#pragma once
// \brief Bird's-eye obstacle footprints on a ground plane and their agreement: a robust ground
// plane fit to a point cloud, the heading frame at the camera's foot point, occupancy grids of
// points in that frame, and precision / recall of one occupancy against another (exact cells and
// with a one-cell tolerance).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace sov::eval {

/// \brief A ground plane up . X + d = 0 in the camera frame (x right, y down, z forward, metres)
/// with its heading frame at the camera's foot point: `up` the unit normal towards the camera (d is
/// the camera's height), `forward` the optical axis projected on the plane, `right` = forward x up.
struct GroundFrame {
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();
  double d = 0;
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();

  /// The frame of the plane n . X + d = 0 (n need not be unit; it is flipped to face the camera).
  static GroundFrame from_plane(const Eigen::Vector3d& n, double d);
  double height(const Eigen::Vector3d& X) const { return up.dot(X) + d; }
  double forward_m(const Eigen::Vector3d& X) const { return forward.dot(X); }
  double lateral_m(const Eigen::Vector3d& X) const { return right.dot(X); }
  /// Angle between `up` and the camera's -y axis, degrees.
  double tilt_deg() const;
};

struct PlaneFitOptions {
  int iterations = 500;        ///< RANSAC hypotheses (minimal sets of 3 points)
  double inlier_m = 0.05;      ///< point-to-plane distance of an inlier
  double max_tilt_deg = 30.0;  ///< the normal within this of the camera's -y axis
  std::uint32_t seed = 1;      ///< deterministic: same points, same plane
  /// Hypotheses are scored on at most this many points (an even stride over the input); the
  /// final least squares and inlier count use every point.
  std::size_t max_scored_points = 20000;
};

struct PlaneFit {
  GroundFrame ground;
  std::size_t inliers = 0;  ///< points within inlier_m of the final plane
};

/// \brief RANSAC on minimal sets of 3 points for the plane with the most inliers whose normal is
/// within max_tilt_deg of -y, then least squares (total, on the inliers' scatter) on its inliers.
/// nullopt with fewer than 3 points or when no hypothesis meets the tilt.
std::optional<PlaneFit> fit_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                         const PlaneFitOptions& options = {});

/// \brief The camera-frame points z = f b / d, x = (u - cx) z / f, y = (v - cy) z / f of the
/// pixels of `disparity` (CV_32F px, <= 0 none) where `mask` (CV_8U, empty = every pixel) is
/// non-zero.
std::vector<Eigen::Vector3d> points_from_disparity(const cv::Mat& disparity, double f_px, double cx,
                                                   double cy, double baseline_m,
                                                   const cv::Mat& mask = cv::Mat());

/// \brief CV_8U, 255 where a scene label (CV_16U, sov/scene/labels.h) is an object id: neither
/// ground nor none.
cv::Mat object_label_mask(const cv::Mat& labels);

/// \brief A bird's-eye grid in a GroundFrame: rows along forward (0..forward_m), columns along
/// lateral (-half_width_m..half_width_m), square cells of cell_m.
struct FootprintGrid {
  double forward_m = 20.0;
  double half_width_m = 5.0;
  double cell_m = 0.2;
  int rows() const;
  int cols() const;
};

/// \brief Heights above the plane a point must have to count: min_exclusive < h <= max_inclusive.
struct HeightBand {
  double min_exclusive = -std::numeric_limits<double>::infinity();
  double max_inclusive = std::numeric_limits<double>::infinity();
};

/// \brief Points per cell (CV_32S, rows x cols of `grid`) of the points inside the grid's
/// footprint (0 <= forward <= forward_m, |lateral| <= half_width_m) and the height band.
cv::Mat count_footprints(const std::vector<Eigen::Vector3d>& points, const GroundFrame& ground,
                         const FootprintGrid& grid, const HeightBand& band = {});

/// \brief CV_8U, 255 where a cell of `counts` (CV_32S) has at least min_points points.
cv::Mat occupied_cells(const cv::Mat& counts, int min_points);

/// \brief Agreement of an occupancy ("ours") with a reference ("gt"), in cells.
struct FootprintScore {
  long long our_cells = 0, gt_cells = 0;
  long long our_matched = 0;      ///< our cells the reference occupies
  long long gt_matched = 0;       ///< reference cells we occupy
  long long our_matched_tol = 0;  ///< our cells with a reference cell in their 3x3 neighbourhood
  long long gt_matched_tol = 0;   ///< reference cells with one of ours in their 3x3 neighbourhood

  /// nullopt when the denominator is 0 (no cell of ours / of the reference).
  std::optional<double> precision() const { return ratio(our_matched, our_cells); }
  std::optional<double> recall() const { return ratio(gt_matched, gt_cells); }
  std::optional<double> precision_tol() const { return ratio(our_matched_tol, our_cells); }
  std::optional<double> recall_tol() const { return ratio(gt_matched_tol, gt_cells); }
  void add(const FootprintScore& o);

 private:
  static std::optional<double> ratio(long long num, long long den) {
    if (den == 0) return std::nullopt;
    return static_cast<double>(num) / static_cast<double>(den);
  }
};

/// \brief Scores `ours` against `gt` (CV_8U occupancies of one size, non-zero occupied).
FootprintScore score_footprints(const cv::Mat& ours, const cv::Mat& gt);

}  // namespace sov::eval

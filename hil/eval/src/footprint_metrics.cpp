#include "sov/eval/footprint_metrics.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "sov/scene/labels.h"

namespace sov::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A plane n . X + d = 0 with |n| = 1 and n facing the camera's -y half-space; nullopt for a
/// degenerate normal.
struct Plane {
  Eigen::Vector3d n;
  double d = 0;
};

std::optional<Plane> oriented(Eigen::Vector3d n, const Eigen::Vector3d& on_plane) {
  const double norm = n.norm();
  if (!(norm > 1e-12)) return std::nullopt;
  n /= norm;
  if (n.y() > 0) n = -n;
  return Plane{n, -n.dot(on_plane)};
}

/// The ground is below the camera (d > 0) and its normal within max_tilt_deg of -y.
bool acceptable(const Plane& p, double cos_max_tilt) {
  return p.d > 0 && -p.n.y() >= cos_max_tilt;
}

/// Total least squares: the plane through the centroid normal to the smallest scatter direction.
std::optional<Plane> least_squares(const std::vector<Eigen::Vector3d>& points, const Plane& around,
                                   double inlier_m) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const Eigen::Vector3d& X : points) {
    if (std::abs(around.n.dot(X) + around.d) > inlier_m) continue;
    sum += X;
    ++n;
  }
  if (n < 3) return std::nullopt;
  const Eigen::Vector3d c = sum / static_cast<double>(n);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& X : points) {
    if (std::abs(around.n.dot(X) + around.d) > inlier_m) continue;
    scatter += (X - c) * (X - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  return oriented(eig.eigenvectors().col(0), c);  // eigenvalues ascending
}

std::size_t count_inliers(const std::vector<Eigen::Vector3d>& points, const Plane& p, double inlier_m) {
  std::size_t n = 0;
  for (const Eigen::Vector3d& X : points) n += std::abs(p.n.dot(X) + p.d) <= inlier_m ? 1 : 0;
  return n;
}

}  // namespace

GroundFrame GroundFrame::from_plane(const Eigen::Vector3d& n, double d) {
  GroundFrame g;
  const double norm = n.norm();
  g.up = n / norm;
  g.d = d / norm;
  if (g.d < 0) {  // the normal towards the camera: the camera's height is positive
    g.up = -g.up;
    g.d = -g.d;
  }
  g.forward = Eigen::Vector3d::UnitZ() - g.up.z() * g.up;
  if (g.forward.norm() < 1e-6) g.forward = -Eigen::Vector3d::UnitY() - g.up.y() * g.up;  // looking down
  g.forward.normalize();
  g.right = g.forward.cross(g.up);
  return g;
}

double GroundFrame::tilt_deg() const {
  return std::acos(std::clamp(-up.y(), -1.0, 1.0)) * 180.0 / kPi;
}

std::optional<PlaneFit> fit_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                         const PlaneFitOptions& options) {
  if (points.size() < 3 || options.iterations < 1) return std::nullopt;
  const double cos_max_tilt = std::cos(options.max_tilt_deg * kPi / 180.0);
  std::vector<Eigen::Vector3d> scored;
  const std::size_t stride =
      std::max<std::size_t>(1, (points.size() + options.max_scored_points - 1) /
                                   std::max<std::size_t>(1, options.max_scored_points));
  for (std::size_t i = 0; i < points.size(); i += stride) scored.push_back(points[i]);
  if (scored.size() < 3) return std::nullopt;

  std::mt19937 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, scored.size() - 1);
  std::optional<Plane> best;
  std::size_t best_count = 0;
  for (int it = 0; it < options.iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const auto p = oriented((scored[b] - scored[a]).cross(scored[c] - scored[a]), scored[a]);
    if (!p || !acceptable(*p, cos_max_tilt)) continue;
    const std::size_t count = count_inliers(scored, *p, options.inlier_m);
    if (count > best_count) {
      best_count = count;
      best = p;
    }
  }
  if (!best) return std::nullopt;

  // Least squares on the inliers of every point, twice: the refit plane's inliers differ a little.
  Plane plane = *best;
  for (int round = 0; round < 2; ++round) {
    const auto refit = least_squares(points, plane, options.inlier_m);
    if (!refit || !acceptable(*refit, cos_max_tilt)) break;
    plane = *refit;
  }
  PlaneFit out;
  out.ground = GroundFrame::from_plane(plane.n, plane.d);
  out.inliers = count_inliers(points, plane, options.inlier_m);
  return out;
}

std::vector<Eigen::Vector3d> points_from_disparity(const cv::Mat& disparity, double f_px, double cx,
                                                   double cy, double baseline_m, const cv::Mat& mask) {
  CV_Assert(disparity.type() == CV_32FC1);
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == disparity.size()));
  std::vector<Eigen::Vector3d> out;
  const double fb = f_px * baseline_m;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* drow = disparity.ptr<float>(v);
    const std::uint8_t* mrow = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (!(drow[u] > 0) || (mrow && mrow[u] == 0)) continue;
      const double z = fb / drow[u];
      out.emplace_back((u - cx) * z / f_px, (v - cy) * z / f_px, z);
    }
  }
  return out;
}

cv::Mat object_label_mask(const cv::Mat& labels) {
  CV_Assert(labels.type() == CV_16UC1);
  cv::Mat mask = (labels != scene::kLabelNone) & (labels != scene::kLabelGround);
  return mask;
}

int FootprintGrid::rows() const {
  return std::max(1, static_cast<int>(std::ceil(forward_m / cell_m - 1e-9)));
}

int FootprintGrid::cols() const {
  return std::max(1, static_cast<int>(std::ceil(2.0 * half_width_m / cell_m - 1e-9)));
}

cv::Mat count_footprints(const std::vector<Eigen::Vector3d>& points, const GroundFrame& ground,
                         const FootprintGrid& grid, const HeightBand& band) {
  const int rows = grid.rows(), cols = grid.cols();
  cv::Mat counts = cv::Mat::zeros(rows, cols, CV_32SC1);
  for (const Eigen::Vector3d& X : points) {
    const double h = ground.height(X), f = ground.forward_m(X), l = ground.lateral_m(X);
    if (!(h > band.min_exclusive && h <= band.max_inclusive)) continue;
    if (!(f >= 0 && f <= grid.forward_m && std::abs(l) <= grid.half_width_m)) continue;
    // The far and the outer edges belong to the last cell.
    const int r = std::min(rows - 1, static_cast<int>(f / grid.cell_m));
    const int c =
        std::clamp(static_cast<int>(std::floor((l + grid.half_width_m) / grid.cell_m)), 0, cols - 1);
    ++counts.at<int>(r, c);
  }
  return counts;
}

cv::Mat occupied_cells(const cv::Mat& counts, int min_points) {
  CV_Assert(counts.type() == CV_32SC1);
  cv::Mat occupied = cv::Mat::zeros(counts.size(), CV_8UC1);
  occupied.setTo(255, counts >= min_points);
  return occupied;
}

void FootprintScore::add(const FootprintScore& o) {
  our_cells += o.our_cells;
  gt_cells += o.gt_cells;
  our_matched += o.our_matched;
  gt_matched += o.gt_matched;
  our_matched_tol += o.our_matched_tol;
  gt_matched_tol += o.gt_matched_tol;
}

FootprintScore score_footprints(const cv::Mat& ours, const cv::Mat& gt) {
  CV_Assert(ours.type() == CV_8UC1 && gt.type() == CV_8UC1 && ours.size() == gt.size());
  cv::Mat ours_near, gt_near;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  // Outside the grid is empty, not a copy of the border.
  cv::dilate(ours, ours_near, k, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(gt, gt_near, k, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  FootprintScore s;
  for (int r = 0; r < ours.rows; ++r) {
    const std::uint8_t* o = ours.ptr<std::uint8_t>(r);
    const std::uint8_t* g = gt.ptr<std::uint8_t>(r);
    const std::uint8_t* on = ours_near.ptr<std::uint8_t>(r);
    const std::uint8_t* gn = gt_near.ptr<std::uint8_t>(r);
    for (int c = 0; c < ours.cols; ++c) {
      if (o[c]) {
        ++s.our_cells;
        s.our_matched += g[c] ? 1 : 0;
        s.our_matched_tol += gn[c] ? 1 : 0;
      }
      if (g[c]) {
        ++s.gt_cells;
        s.gt_matched += o[c] ? 1 : 0;
        s.gt_matched_tol += on[c] ? 1 : 0;
      }
    }
  }
  return s;
}

}  // namespace sov::eval

#include "region_merge.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <Eigen/Eigenvalues>

namespace sov::segmentation {
namespace {

constexpr float kOnTopTolerance_m = 0.10f;

/// A region's heading-frame box and point moments.
struct Box3 {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  double n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  bool empty() const { return lo.x() > hi.x(); }
  void add(const Box3& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
    n += o.n;
    sum += o.sum;
    sum_sq += o.sum_sq;
  }
};

/// A wall by the moments: a near-vertical best-fit plane, thin, and wide and tall (a uniform
/// spread's extent is sqrt(12) standard deviations). object_properties.h decides the final class.
bool wall_like(const Box3& b, const ObstacleConfig& config) {
  if (b.n < 3) return false;
  const Eigen::Vector3d mean = b.sum / b.n;
  const Eigen::Matrix3d cov = b.sum_sq / b.n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (std::abs(normal.y()) > std::sin(config.wall_max_tilt_deg * std::numbers::pi / 180.0)) return false;
  if (std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > config.wall_max_thickness_m) return false;
  const Eigen::Vector3d along = Eigen::Vector3d::UnitY().cross(normal).normalized();
  const double width = std::sqrt(12.0 * std::max(0.0, along.dot(cov * along)));
  const double height = std::sqrt(12.0 * std::max(0.0, cov(1, 1)));
  return width >= config.wall_min_width_m && height >= config.wall_min_height_m;
}

/// Heading-frame coordinates (right, up, forward) of a camera-frame point; without a ground
/// plane the camera's axes (x, -y, z).
Eigen::Vector3f heading_coords(const FrameContext& ctx, const Eigen::Vector3f& X) {
  if (!ctx.ground) return {X.x(), -X.y(), X.z()};
  const GroundModel& g = *ctx.ground;
  return {static_cast<float>(g.right.cast<float>().dot(X)), g.height(X),
          static_cast<float>(g.forward.cast<float>().dot(X))};
}

float box_gap(float lo_a, float hi_a, float lo_b, float hi_b) {
  return std::max(0.0f, std::max(lo_a, lo_b) - std::min(hi_a, hi_b));
}

int find_root(std::vector<int>& parent, int k) {
  while (parent[static_cast<std::size_t>(k)] != k) {
    parent[static_cast<std::size_t>(k)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(k)])];
    k = parent[static_cast<std::size_t>(k)];
  }
  return k;
}

}  // namespace

void merge_close_regions(const FrameContext& ctx, const ObstacleConfig& config, UDisparityRegions& regions) {
  const auto r_count = static_cast<std::size_t>(regions.count);
  regions.region_parts.assign(r_count, 1);
  if (r_count < 2) return;
  const auto& pts = *ctx.points;
  std::vector<Box3> boxes(r_count);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int r = regions.point_region[i];
    if (r < 0) continue;
    Box3& b = boxes[static_cast<std::size_t>(r)];
    const Eigen::Vector3f h = heading_coords(ctx, pts[i].p_cam);
    b.lo = b.lo.cwiseMin(h);
    b.hi = b.hi.cwiseMax(h);
    const Eigen::Vector3d hd = h.cast<double>();
    b.n += 1;
    b.sum += hd;
    b.sum_sq += hd * hd.transpose();
  }
  // A wall is a boundary to follow, never part of a cluster of the objects beside it.
  // Two wall planes are two walls (the wall ahead and the one beside the path meet at a corner),
  // whatever joins them.
  std::vector<std::uint8_t> wall(r_count), plane(r_count);
  for (std::size_t r = 0; r < r_count; ++r) {
    plane[r] = regions.region_wall[r];
    wall[r] = regions.region_wall[r] != 0 || wall_like(boxes[r], config);
  }
  // Union-find over the pairs; the boxes of a merged group grow, so repeat until nothing merges.
  std::vector<int> parent(r_count);
  std::iota(parent.begin(), parent.end(), 0);
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t a = 0; a < r_count; ++a) {
      if (parent[a] != static_cast<int>(a) || boxes[a].empty()) continue;
      for (std::size_t b = a + 1; b < r_count; ++b) {
        if (parent[b] != static_cast<int>(b) || boxes[b].empty()) continue;
        if (wall[a] != wall[b] || (plane[a] != 0 && plane[b] != 0)) continue;
        const Box3 &A = boxes[a], &B = boxes[b];
        const float z = std::max(0.0f, std::min(A.lo.z(), B.lo.z()));
        const float gap = config.merge_gap_m + config.merge_gap_per_m * z;
        float vertical_gap = gap;
        if (regions.region_hanging[a] != regions.region_hanging[b]) {
          // A hanging part joins a standing one only sitting on it (a person's head on the
          // torso): never beside a taller one (a sign on its pole), nor over one with a gap
          // between them (a sign over a crate: head_height_sit_gap_m).
          const Box3& top = regions.region_hanging[a] != 0 ? A : B;
          const Box3& bottom = regions.region_hanging[a] != 0 ? B : A;
          if (bottom.hi.y() > top.lo.y() + kOnTopTolerance_m) continue;
          vertical_gap = std::min(gap, config.head_height_sit_gap_m);
        }
        bool close = true;
        for (int k = 0; k < 3 && close; ++k)
          close = box_gap(A.lo[k], A.hi[k], B.lo[k], B.hi[k]) < (k == 1 ? vertical_gap : gap);
        if (!close) continue;
        parent[b] = static_cast<int>(a);
        regions.region_hanging[a] = regions.region_hanging[a] != 0 && regions.region_hanging[b] != 0;
        plane[a] = plane[a] != 0 || plane[b] != 0;
        regions.region_parts[a] += regions.region_parts[b];
        boxes[a].add(B);
        boxes[b] = Box3{};
        merged = true;
      }
    }
  }
  std::vector<int> index(r_count, -1);
  std::vector<std::uint8_t> hanging, walls;
  std::vector<int> parts;
  int count = 0;
  for (std::size_t r = 0; r < r_count; ++r) {
    const auto root = static_cast<std::size_t>(find_root(parent, static_cast<int>(r)));
    if (index[root] < 0) {
      index[root] = count++;
      hanging.push_back(regions.region_hanging[root]);
      walls.push_back(wall[root]);
      parts.push_back(regions.region_parts[root]);
    }
    index[r] = index[root];
  }
  for (int& r : regions.point_region) {
    if (r >= 0) r = index[static_cast<std::size_t>(r)];
  }
  regions.region_hanging = std::move(hanging);
  regions.region_wall = std::move(walls);
  regions.region_parts = std::move(parts);
  regions.count = count;
}

}  // namespace sov::segmentation

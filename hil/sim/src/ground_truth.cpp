#include "sov/sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sov::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinBlockerHeightM = 0.05;  // lower things (kerb-less ground texture) do not block

/// Keeps the part of a convex polygon where a*x + b*y <= c (Sutherland-Hodgman, one edge).
std::vector<Vector2d> clip(const std::vector<Vector2d>& poly, double a, double b, double c) {
  std::vector<Vector2d> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d& p = poly[i];
    const Vector2d& q = poly[(i + 1) % n];
    const double fp = a * p.x() + b * p.y() - c, fq = a * q.x() + b * q.y() - c;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

struct Footprint {
  Vector2d lo, hi;
};

/// Free depth of the corridor of width w along unit direction dir from foot, capped at max_depth.
double corridor_depth(const std::vector<Footprint>& blockers, const Vector2d& foot, const Vector2d& dir,
                      double w, double max_depth) {
  const Vector2d perp(dir.y(), -dir.x());
  double depth = max_depth;
  for (const Footprint& b : blockers) {
    std::vector<Vector2d> poly;
    for (const Vector2d& c : {Vector2d(b.lo.x(), b.lo.y()), Vector2d(b.hi.x(), b.lo.y()),
                              Vector2d(b.hi.x(), b.hi.y()), Vector2d(b.lo.x(), b.hi.y())}) {
      poly.emplace_back((c - foot).dot(dir), (c - foot).dot(perp));  // (forward, lateral)
    }
    poly = clip(poly, 0, 1, w / 2);
    if (!poly.empty()) poly = clip(poly, 0, -1, w / 2);
    if (!poly.empty()) poly = clip(poly, -1, 0, 0);
    for (const Vector2d& p : poly) depth = std::min(depth, p.x());
  }
  return std::max(depth, 0.0);
}

}  // namespace

scene::GroundPlane ground_plane_in_camera(const Eigen::Isometry3d& T_world_cam) {
  const Vector3d n = T_world_cam.linear().transpose() * Vector3d::UnitZ();
  scene::GroundPlane g;
  for (int k = 0; k < 3; ++k) g.normal[k] = n[k];
  g.d = T_world_cam.translation().z();
  g.camera_height_m = g.d;
  return g;
}

namespace {

/// The blockers of the free corridor and the heading frame at the camera's foot point.
struct CorridorGeometry {
  std::vector<Footprint> blockers;
  Vector2d foot, heading, right;
  Vector2d direction(double azimuth_deg) const {
    const double a = azimuth_deg * kPi / 180.0;
    return Vector2d(std::cos(a) * heading + std::sin(a) * right);
  }
};

CorridorGeometry corridor_geometry(const SceneSnapshot& snapshot, const Eigen::Isometry3d& T_world_cam,
                                   const VolumeOfInterest& voi, double min_pit_depth_m) {
  CorridorGeometry g;
  for (const PlacedPrimitive& pp : snapshot.prims) {
    Vector3d lo, hi;
    pp.prim.bounds(&lo, &hi);
    const bool blocks = pp.prim.kind == PrimitiveKind::kPit
                            ? -lo.z() >= min_pit_depth_m
                            : (hi.z() > kMinBlockerHeightM && lo.z() < voi.up_m);
    if (blocks) g.blockers.push_back({lo.head<2>(), hi.head<2>()});
  }
  g.foot = T_world_cam.translation().head<2>();
  const Vector3d z_axis = T_world_cam.linear().col(2);
  g.heading = z_axis.head<2>().normalized();
  g.right = Vector2d(g.heading.y(), -g.heading.x());
  return g;
}

}  // namespace

double true_corridor_depth(const SceneSnapshot& snapshot, const Eigen::Isometry3d& T_world_cam,
                           double azimuth_deg, double width_m, const VolumeOfInterest& voi,
                           double min_pit_depth_m) {
  const CorridorGeometry g = corridor_geometry(snapshot, T_world_cam, voi, min_pit_depth_m);
  return corridor_depth(g.blockers, g.foot, g.direction(azimuth_deg), width_m, voi.forward_m);
}

std::optional<scene::FreeSpace> true_free_space(const SceneSnapshot& snapshot,
                                                const Eigen::Isometry3d& T_world_cam,
                                                const VolumeOfInterest& voi,
                                                const FreeSpaceOptions& options) {
  const CorridorGeometry g = corridor_geometry(snapshot, T_world_cam, voi, options.min_pit_depth_m);
  // Azimuths by increasing |a| (0, -1, +1, -2, ...): the first strictly deeper one wins.
  double best_az = 0, best_depth = -1;
  const int steps = static_cast<int>(std::floor(options.max_azimuth_deg / options.step_deg + 1e-9));
  for (int k = 0; k <= 2 * steps; ++k) {
    const int i = (k + 1) / 2 * (k % 2 == 1 ? -1 : 1);
    const double az = i * options.step_deg;
    const double depth =
        corridor_depth(g.blockers, g.foot, g.direction(az), options.min_width_m, voi.forward_m);
    if (depth > best_depth + 1e-9) best_depth = depth, best_az = az;
  }
  if (best_depth <= 0) return std::nullopt;
  double width = options.min_width_m;
  for (double w = options.min_width_m + 0.05; w <= options.max_width_m + 1e-9; w += 0.05) {
    if (corridor_depth(g.blockers, g.foot, g.direction(best_az), w, voi.forward_m) < best_depth - 1e-9) break;
    width = w;
  }
  return scene::FreeSpace{best_az, best_depth, width};
}

scene::SceneFrame extract_scene_frame(const Scene& scene, const SceneSnapshot& snapshot,
                                      const CameraModel& camera, const Eigen::Isometry3d& T_world_cam0,
                                      const View& left, TimestampNs t, std::int64_t frame,
                                      const VolumeOfInterest& voi) {
  scene::SceneFrame out;
  out.t = t;
  out.frame = frame;
  const scene::GroundPlane g = ground_plane_in_camera(T_world_cam0);
  out.ground = g;
  const scene::VoiMembership inside(g, voi);

  struct Stats {
    int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max(), u1 = -1, v1 = -1;
    long voi_pixels = 0;
    Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
    Vector3d hi = -lo;
    double nearest = std::numeric_limits<double>::infinity();
  };
  std::vector<Stats> stats(scene.objects.size());
  for (int v = 0; v < camera.height; ++v) {
    const auto* ids = left.ids.ptr<std::int32_t>(v);
    const auto* depth = left.depth.ptr<float>(v);
    const double yn = (v + 0.5 - camera.cy) / camera.f_px;
    for (int u = 0; u < camera.width; ++u) {
      const int id = ids[u];
      if (id <= 0 || id > static_cast<int>(stats.size())) continue;
      Stats& s = stats[id - 1];
      s.u0 = std::min(s.u0, u), s.v0 = std::min(s.v0, v), s.u1 = std::max(s.u1, u + 1),
      s.v1 = std::max(s.v1, v + 1);
      const double z = depth[u];
      const Vector3d X(z * (u + 0.5 - camera.cx) / camera.f_px, z * yn, z);
      if (!inside.contains(X.x(), X.y(), X.z())) continue;
      ++s.voi_pixels;
      s.lo = s.lo.cwiseMin(X), s.hi = s.hi.cwiseMax(X);
      s.nearest = std::min(s.nearest, X.norm());
    }
  }
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const Stats& s = stats[i];
    if (s.voi_pixels == 0) continue;
    const SimObject& o = scene.objects[i];
    scene::SceneObject so;
    so.id = o.id;
    so.object_class = o.object_class;
    so.dynamic = o.dynamic();
    so.head_height = o.head_height;
    so.bbox[0] = s.u0, so.bbox[1] = s.v0, so.bbox[2] = s.u1, so.bbox[3] = s.v1;
    const Vector3d c = (s.lo + s.hi) / 2, size = s.hi - s.lo;
    for (int k = 0; k < 3; ++k) so.center[k] = c[k], so.size[k] = size[k];
    so.distance_m = s.nearest;
    so.azimuth_deg = scene::azimuth_deg_of(c.x(), c.z());
    out.objects.push_back(so);
  }
  out.free_space = true_free_space(snapshot, T_world_cam0, voi);
  return out;
}

cv::Mat depth_to_mm_u16(const cv::Mat& depth_m) {
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    auto* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const long mm = z[u] > 0 ? static_cast<long>(z[u] * 1000.0 + 0.5) : 0;
      o[u] = static_cast<std::uint16_t>(mm > 65535 ? 0 : mm);
    }
  }
  return out;
}

cv::Mat depth_to_disparity_u16(const cv::Mat& depth_m, const CameraModel& camera) {
  cv::Mat out(depth_m.size(), CV_16UC1);
  const double fb256 = camera.f_px * camera.baseline_m * 256.0;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    auto* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const long d = z[u] > 0 ? static_cast<long>(fb256 / z[u] + 0.5) : 0;
      o[u] = static_cast<std::uint16_t>(d > 65535 ? 0 : d);
    }
  }
  return out;
}

cv::Mat ids_to_labels_u16(const cv::Mat& ids) {
  cv::Mat out(ids.size(), CV_16UC1);
  for (int v = 0; v < ids.rows; ++v) {
    const auto* in = ids.ptr<std::int32_t>(v);
    auto* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < ids.cols; ++u) {
      const std::int32_t id = in[u];
      o[u] = id == kGroundId ? scene::kLabelGround
             : id <= 0       ? scene::kLabelNone
                             : static_cast<std::uint16_t>(std::min<std::int32_t>(id, scene::kMaxObjectLabel));
    }
  }
  return out;
}

}  // namespace sov::sim

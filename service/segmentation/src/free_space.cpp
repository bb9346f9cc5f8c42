#include "free_space.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "parallel_chunks.h"

namespace sov::segmentation {
namespace {

constexpr float kDegPerRad = static_cast<float>(180.0 / std::numbers::pi);
constexpr int kMinPointsPerChunk = 8192;  // parallel_chunks.h

/// Accumulated weight of one map cell and its points furthest round to either side: a cell stands
/// for the points between them, so an obstacle keeps its full angular extent (its mean would
/// shrink it by up to half a cell each side, 4 cm at 4.5 m).
struct Cell {
  float weight = 0;
  float theta_lo = 1e9f, theta_hi = -1e9f;
  PolarBlocker lo, hi;
};

}  // namespace

std::vector<PolarBlocker> polar_blockers(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<float>& weight,
                                         const std::vector<Eigen::Vector3f>& always,
                                         const GroundModel& ground, const FreeSpaceConfig& config,
                                         const SceneVolume& voi) {
  std::vector<PolarBlocker> out;
  const std::size_t n = points.size() + always.size();
  if (n == 0 || !(config.theta_bin_deg > 0) || !(config.range_bin_m > 0)) return out;
  // Azimuth all round (a corridor turned 40 deg sees points 90 deg off the heading); range out to
  // twice the VOI's depth, beyond which nothing can cut a corridor capped at forward_m within
  // +-60 deg of it.
  const int n_theta = static_cast<int>(std::ceil(360.0f / config.theta_bin_deg));
  const float max_range = 2 * voi.forward_m;
  const int n_range = static_cast<int>(std::ceil(max_range / config.range_bin_m));
  // The map, kept from call to call by the calling thread (a new one is 1 MB to clear), clear
  // between calls: only the cells a call touched are reset at its end, and only they are scanned.
  thread_local std::vector<Cell> map_buffer;
  thread_local std::vector<int> touched_buffer;
  std::vector<Cell>& map = map_buffer;
  std::vector<int>& touched = touched_buffer;
  if (map.size() != static_cast<std::size_t>(n_theta) * n_range) {
    map.assign(static_cast<std::size_t>(n_theta) * n_range, Cell{});
  }
  touched.clear();
  const Eigen::Vector3f fwd = ground.forward.cast<float>(), right = ground.right.cast<float>();
  const float big = std::max(config.min_cell_area_m2, 1e-6f);
  // Each point's cell and azimuth (a hypot and an atan2 a point, the most of the work) in
  // parallel; then the cells' sums in the points' order, as one loop would add them.
  struct Polar {
    int cell = -1;  ///< -1: out of range
    float theta = 0, f = 0, l = 0;
  };
  // The calling thread's buffer, kept from call to call: a new one of some MB a call costs its
  // page faults (seen in the cold start's frames). The workers reach it through the reference
  // (the thread_local's name in their code would be their own, empty one).
  thread_local std::vector<Polar> buffer;
  std::vector<Polar>& polar = buffer;
  if (polar.capacity() < n) {
    polar.clear();
    polar.reserve(n + n / 4);  // room for the next calls' few more points
  }
  polar.assign(n, Polar{});
  parallel_chunks(Chunks(static_cast<int>(n), kMinPointsPerChunk), [&](int, int begin, int end) {
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      const Eigen::Vector3f& X = i < points.size() ? points[i] : always[i - points.size()];
      const float f = fwd.dot(X), l = right.dot(X);
      const float r = std::hypot(f, l);
      if (!(r < max_range)) continue;
      const float theta = std::atan2(l, f) * kDegPerRad + 180.0f;
      const int ti = std::clamp(static_cast<int>(theta / config.theta_bin_deg), 0, n_theta - 1);
      const int ri = std::min(n_range - 1, static_cast<int>(r / config.range_bin_m));
      polar[i] = {ti * n_range + ri, theta, f, l};
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const Polar& p = polar[i];
    if (p.cell < 0) continue;
    const float w = i < points.size() ? (i < weight.size() ? weight[i] : big) : big;
    Cell& c = map[static_cast<std::size_t>(p.cell)];
    if (c.theta_hi == Cell{}.theta_hi) touched.push_back(p.cell);  // its first point (theta is 0..360)
    c.weight += w;
    if (p.theta < c.theta_lo) c.theta_lo = p.theta, c.lo = {p.f, p.l};
    if (p.theta > c.theta_hi) c.theta_hi = p.theta, c.hi = {p.f, p.l};
  }
  // A cell with points blocks when its 3x3 neighbourhood holds enough surface: the end of an
  // obstacle (a cell it only just reaches into) blocks with the rest of it, while a sparse cluster
  // of outliers needs the surface on its own.
  auto weight_at = [&](int ti, int ri) {
    ti = (ti + n_theta) % n_theta;  // azimuth wraps round
    return ri < 0 || ri >= n_range ? 0.0f : map[static_cast<std::size_t>(ti) * n_range + ri].weight;
  };
  // The cells with points in the map's order (azimuth, then range), as a scan of every cell finds
  // them; the untouched ones hold no weight.
  std::sort(touched.begin(), touched.end());
  for (const int cell : touched) {
    const Cell& c = map[static_cast<std::size_t>(cell)];
    if (!(c.weight > 0)) continue;
    const int ti = cell / n_range, ri = cell % n_range;
    float support = 0;
    for (int dt = -1; dt <= 1; ++dt) {
      for (int dr = -1; dr <= 1; ++dr) support += weight_at(ti + dt, ri + dr);
    }
    if (support < config.min_cell_area_m2) continue;
    out.push_back(c.lo);
    if (c.theta_hi > c.theta_lo) out.push_back(c.hi);
  }
  for (const int cell : touched) map[static_cast<std::size_t>(cell)] = Cell{};
  return out;
}

double corridor_depth(const std::vector<PolarBlocker>& blockers, double azimuth_deg, double width_m,
                      double max_depth_m, double behind_m) {
  const double a = azimuth_deg / kDegPerRad, ca = std::cos(a), sa = std::sin(a), half = width_m / 2;
  double depth = max_depth_m;
  for (const PolarBlocker& b : blockers) {
    const double along = b.forward * ca + b.lateral * sa;
    const double across = b.lateral * ca - b.forward * sa;
    if (along > -behind_m && std::abs(across) < half) depth = std::min(depth, along);
  }
  return std::max(depth, 0.0);
}

void BlockerMemory::update(const FrameContext& ctx, const FreeSpaceConfig& config,
                           std::vector<Eigen::Vector3f>& points, std::vector<float>& weight,
                           const std::vector<std::uint8_t>& remember) {
  // This frame's points to remember, age 0, then the remembered ones still out of view, a frame
  // older; those are appended to `points` too. Written by index into vectors sized once (at most
  // all of them), then cut to what was written: no growth, one store a point and vector.
  const std::size_t n_now = points.size();
  kept_.resize(n_now + memory_.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < n_now; ++i) {
    if (i >= remember.size() || remember[i] == 0) continue;
    kept_[k++] = {points[i], weight[i], 0};
  }
  if (ctx.ground && ctx.motion_confidence > 0 && config.memory_frames > 0) {
    const Eigen::Isometry3f T = ctx.T_curr_prev.cast<float>();
    const Eigen::Vector3f fwd = ctx.ground->forward.cast<float>();
    const pipeline::RectifiedGeometry& g = ctx.geometry;
    const auto f = static_cast<float>(g.f_px), cx = static_cast<float>(g.cx), cy = static_cast<float>(g.cy);
    const auto w = static_cast<float>(g.size.width), h = static_cast<float>(g.size.height);
    points.resize(n_now + memory_.size());
    weight.resize(n_now + memory_.size());
    std::size_t out = n_now;
    for (const Remembered& r : memory_) {
      if (r.age >= config.memory_frames) continue;  // too old: not moved at all
      const Eigen::Vector3f X = T * r.X;
      if (fwd.dot(X) <= -config.keep_behind_m) continue;
      if (X.z() > 0.1f) {
        const float u = f * X.x() / X.z() + cx, v = f * X.y() / X.z() + cy;
        if (u >= 0 && v >= 0 && u < w && v < h) continue;  // in view: this frame's points say what is there
      }
      points[out] = X;
      weight[out] = r.weight;
      ++out;
      kept_[k++] = {X, r.weight, r.age + 1};
    }
    points.resize(out);
    weight.resize(out);
  }
  kept_.resize(k);
  std::swap(memory_, kept_);
}

FreeSpaceBlockers free_space_blockers(const FrameContext& ctx, const FreeSpaceConfig& config,
                                      const SceneVolume& voi, BlockerMemory* memory) {
  FreeSpaceBlockers out;
  if (!(config.azimuth_step_deg > 0) || !(config.min_width_m > 0)) return out;
  out.valid = true;
  // Without a plane the camera frame stands in for the heading frame (level, 1.6 m up).
  out.ground = ctx.ground.value_or(GroundModel{});
  std::vector<Eigen::Vector3f> points;
  std::vector<float> weight;
  std::vector<std::uint8_t> remember;
  if (ctx.points != nullptr) {
    const auto& pts = *ctx.points;
    const double px_m = config.model_pixel_px / std::max(ctx.geometry.f_px, 1.0);
    points.reserve(pts.size());
    weight.reserve(pts.size());
    remember.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i < ctx.is_ground.size() && ctx.is_ground[i] != 0) continue;
      if (ctx.ground && i < ctx.height.size() &&
          (ctx.height[i] < config.min_blocker_height_m || ctx.height[i] > voi.up_m)) {
        continue;
      }
      const double side = pts[i].p_cam.z() * px_m;
      points.push_back(pts[i].p_cam);
      weight.push_back(static_cast<float>(side * side));
      // A moving person is not where the camera's motion would put them; a point of one frame's
      // disparity (the cold start's) may be a mismatch that the next frames would not confirm.
      remember.push_back(!pts[i].dynamic && pts[i].confidence >= config.memory_min_confidence ? 1 : 0);
    }
  }
  if (memory != nullptr) memory->update(ctx, config, points, weight, remember);
  out.blockers = polar_blockers(points, weight, {}, out.ground, config, voi);
  return out;
}

std::optional<scene::FreeSpace> find_free_space(const FrameContext& ctx, const NegativeResult& negatives,
                                                const FreeSpaceConfig& config, const SceneVolume& voi,
                                                BlockerMemory* memory) {
  return find_free_space(free_space_blockers(ctx, config, voi, memory), negatives, config, voi);
}

std::optional<scene::FreeSpace> find_free_space(const FreeSpaceBlockers& obstacles,
                                                const NegativeResult& negatives,
                                                const FreeSpaceConfig& config, const SceneVolume& voi) {
  if (!obstacles.valid) return std::nullopt;
  if (negatives.under_foot) return std::nullopt;  // standing over a hole: no way is free
  const GroundModel& ground = obstacles.ground;
  const std::vector<PolarBlocker>& blockers = obstacles.blockers;
  std::vector<Eigen::Vector3f> hole_points = negatives.blockers;
  hole_points.insert(hole_points.end(), negatives.tentative_blockers.begin(),
                     negatives.tentative_blockers.end());
  const std::vector<PolarBlocker> holes = polar_blockers({}, {}, hole_points, ground, config, voi);
  const double margin = std::max(0.0f, config.negative_margin_m);
  // `clearance` widens the corridor against the obstacles only: the holes have their margin.
  auto depth_of = [&](double azimuth_deg, double width_m, double clearance = 0) {
    return std::min(corridor_depth(blockers, azimuth_deg, width_m + 2 * clearance, voi.forward_m),
                    corridor_depth(holes, azimuth_deg, width_m + 2 * margin, voi.forward_m, margin));
  };

  // Azimuths by increasing |a| (0, -1, +1, -2, ...), as the ground truth orders them: the first of
  // those within depth_tolerance_m of the deepest wins.
  const int steps = static_cast<int>(std::floor(config.max_azimuth_deg / config.azimuth_step_deg + 1e-6f));
  std::vector<double> azimuth, depth;
  double deepest = 0;
  for (int k = 0; k <= 2 * steps; ++k) {
    const int i = (k + 1) / 2 * (k % 2 == 1 ? -1 : 1);
    azimuth.push_back(i * static_cast<double>(config.azimuth_step_deg));
    depth.push_back(depth_of(azimuth.back(), config.min_width_m));
    deepest = std::max(deepest, depth.back());
  }
  if (!(deepest > 0)) return std::nullopt;
  // Among those, the first whose corridor is as deep with clearance_m more room from the
  // obstacles on either side: the best direction grazes the obstacle it turns round, and the
  // edge of its points is centimetres off; where none keeps the clearance (a gap only just wide
  // enough), the first one without it.
  std::size_t best = depth.size();
  for (std::size_t k = 0; k < depth.size() && config.clearance_m > 0; ++k) {
    if (depth[k] >= deepest - config.depth_tolerance_m &&
        depth_of(azimuth[k], config.min_width_m, config.clearance_m) >= deepest - config.depth_tolerance_m) {
      best = k;
      break;
    }
  }
  if (best == depth.size()) {
    best = 0;
    while (depth[best] < deepest - config.depth_tolerance_m) ++best;
  }

  scene::FreeSpace out{azimuth[best], depth[best], config.min_width_m};
  for (double w = config.min_width_m + 0.05; w <= config.max_width_m + 1e-6; w += 0.05) {
    if (depth_of(out.azimuth_deg, w) < out.depth_m - 1e-6) break;
    out.width_m = w;
  }
  return out;
}

}  // namespace sov::segmentation

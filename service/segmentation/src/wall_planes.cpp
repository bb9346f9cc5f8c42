#include "wall_planes.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace sov::segmentation {
namespace {

constexpr std::size_t kMaxSamples = 3000;
constexpr int kIterations = 80;
constexpr int kMaxWalls = 3;
constexpr float kMinPairDistanceM = 0.5f;  // the two points that define a candidate line
constexpr float kMaxRunGapM = 0.4f;        // a wall is contiguous along its line

struct TopPoint {
  float l, f, h;  ///< lateral, forward, height (heading frame)
};

/// A line n . (l, f) = c of the top view with the wall's extent t0..t1 along d = (-n.f, n.l).
struct WallLine {
  float nl = 0, nf = 0, c = 0, t0 = 0, t1 = 0;
  float distance(float l, float f) const { return std::abs(nl * l + nf * f - c); }
  float along(float l, float f) const { return -nf * l + nl * f; }
};

/// The widest contiguous run of `t` (sorted in place) with gaps under kMaxRunGapM: its ends.
std::pair<float, float> widest_run(std::vector<float>& t) {
  std::sort(t.begin(), t.end());
  std::pair<float, float> best{0, 0};
  std::size_t start = 0;
  for (std::size_t k = 1; k <= t.size(); ++k) {
    if (k == t.size() || t[k] - t[k - 1] > kMaxRunGapM) {
      if (t[k - 1] - t[start] > best.second - best.first) best = {t[start], t[k - 1]};
      start = k;
    }
  }
  return best;
}

}  // namespace

WallPoints extract_walls(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                         const ObstacleConfig& config) {
  const auto& pts = *ctx.points;
  WallPoints out;
  out.point_wall.assign(pts.size(), -1);
  if (!ctx.ground || ctx.height.size() != pts.size()) return out;
  const Eigen::Vector3f right = ctx.ground->right.cast<float>(), forward = ctx.ground->forward.cast<float>();
  std::size_t candidates = 0;
  for (std::uint8_t s : selected) candidates += s;
  if (candidates < 2) return out;
  const std::size_t stride = std::max<std::size_t>(1, candidates / kMaxSamples);
  std::vector<TopPoint> sample;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (selected[i] == 0 || seen++ % stride != 0) continue;
    sample.push_back({right.dot(pts[i].p_cam), forward.dot(pts[i].p_cam), ctx.height[i]});
  }
  const float tol = config.wall_inlier_m;
  std::minstd_rand rng(1);  // deterministic: the same frame gives the same walls
  std::vector<WallLine> walls;
  std::vector<float> along, heights;
  while (static_cast<int>(walls.size()) < kMaxWalls && sample.size() >= 2) {
    std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
    WallLine best;
    std::size_t best_inliers = 0;
    for (int it = 0; it < kIterations; ++it) {
      const TopPoint &a = sample[pick(rng)], &b = sample[pick(rng)];
      const float dl = b.l - a.l, df = b.f - a.f, len = std::hypot(dl, df);
      if (len < kMinPairDistanceM) continue;
      WallLine line{df / len, -dl / len, 0, 0, 0};
      line.c = line.nl * a.l + line.nf * a.f;
      std::size_t inliers = 0;
      for (const TopPoint& p : sample) inliers += line.distance(p.l, p.f) < tol ? 1 : 0;
      if (inliers > best_inliers) {
        best_inliers = inliers;
        best = line;
      }
    }
    if (best_inliers < 2) break;
    along.clear();
    for (const TopPoint& p : sample) {
      if (best.distance(p.l, p.f) < tol) along.push_back(best.along(p.l, p.f));
    }
    std::tie(best.t0, best.t1) = widest_run(along);
    heights.clear();
    for (const TopPoint& p : sample) {
      const float t = best.along(p.l, p.f);
      if (best.distance(p.l, p.f) < tol && t >= best.t0 && t <= best.t1) heights.push_back(p.h);
    }
    if (best.t1 - best.t0 < config.wall_min_width_m || heights.size() < 2) break;
    std::sort(heights.begin(), heights.end());
    const auto q =
        static_cast<std::size_t>(config.extent_percentile * static_cast<float>(heights.size() - 1));
    if (heights[heights.size() - 1 - q] - heights[q] < config.wall_min_height_m) break;
    walls.push_back(best);
    std::erase_if(sample, [&](const TopPoint& p) {
      const float t = best.along(p.l, p.f);
      return best.distance(p.l, p.f) < tol && t >= best.t0 - tol && t <= best.t1 + tol;
    });
  }
  out.count = static_cast<int>(walls.size());
  if (walls.empty()) return out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (selected[i] == 0) continue;
    const float l = right.dot(pts[i].p_cam), f = forward.dot(pts[i].p_cam);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const float t = walls[w].along(l, f);
      if (walls[w].distance(l, f) < tol && t >= walls[w].t0 - tol && t <= walls[w].t1 + tol) {
        out.point_wall[i] = static_cast<int>(w);
        break;
      }
    }
  }
  return out;
}

}  // namespace sov::segmentation

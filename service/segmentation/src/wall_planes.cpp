#include "wall_planes.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <tuple>

namespace sov::segmentation {
namespace {

constexpr std::size_t kMaxSamples = 1500;
constexpr int kIterations = 80;
constexpr int kMaxWalls = 3;
constexpr std::size_t kCheckedLines = 6;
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

/// Is `line` a wall: its inliers' widest contiguous run (t0, t1, set on the line) at least
/// wall_min_width_m wide and wall_min_height_m tall?
bool wall_extent(const std::vector<TopPoint>& sample, float tol, const ObstacleConfig& config, WallLine& line,
                 std::vector<float>& along, std::vector<float>& heights) {
  along.clear();
  for (const TopPoint& p : sample) {
    if (line.distance(p.l, p.f) < tol) along.push_back(line.along(p.l, p.f));
  }
  if (along.size() < 2) return false;
  std::tie(line.t0, line.t1) = widest_run(along);
  if (line.t1 - line.t0 < config.wall_min_width_m) return false;
  heights.clear();
  for (const TopPoint& p : sample) {
    const float t = line.along(p.l, p.f);
    if (line.distance(p.l, p.f) < tol && t >= line.t0 && t <= line.t1) heights.push_back(p.h);
  }
  if (heights.size() < 2) return false;
  std::sort(heights.begin(), heights.end());
  const auto q = static_cast<std::size_t>(config.extent_percentile * static_cast<float>(heights.size() - 1));
  return heights[heights.size() - 1 - q] - heights[q] >= config.wall_min_height_m;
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
  std::vector<std::pair<std::size_t, WallLine>> lines;
  while (static_cast<int>(walls.size()) < kMaxWalls && sample.size() >= 2) {
    std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
    lines.clear();
    for (int it = 0; it < kIterations; ++it) {
      const TopPoint &a = sample[pick(rng)], &b = sample[pick(rng)];
      const float dl = b.l - a.l, df = b.f - a.f, len = std::hypot(dl, df);
      if (len < kMinPairDistanceM) continue;
      WallLine line{df / len, -dl / len, 0, 0, 0};
      line.c = line.nl * a.l + line.nf * a.f;
      std::size_t inliers = 0;
      for (const TopPoint& p : sample) inliers += line.distance(p.l, p.f) < tol ? 1 : 0;
      lines.emplace_back(inliers, line);
    }
    // The best supported lines in turn: the first that is a wall (the plane of a sign or of a
    // box's face may have more points than a dark wall).
    const std::size_t checked = std::min<std::size_t>(kCheckedLines, lines.size());
    std::partial_sort(lines.begin(), lines.begin() + static_cast<std::ptrdiff_t>(checked), lines.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    std::optional<WallLine> found;
    for (std::size_t k = 0; k < checked && !found; ++k) {
      WallLine line = lines[k].second;
      if (wall_extent(sample, tol, config, line, along, heights)) found = line;
    }
    if (!found) break;
    const WallLine best = *found;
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

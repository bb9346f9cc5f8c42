#include "wall_planes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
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
constexpr float kSameLineCos = 0.996f;     // lines within 5 deg and wall_inlier_m are one
constexpr float kBinM = 0.2f;              // slices along a wall for its height (wall_extent)
constexpr int kMaxBins = 256;

struct TopPoint {
  float l, f, h;  ///< lateral, forward, height (heading frame)
  bool at_side;   ///< its pixel within wall_cut_side_px of the image's left or right side
};

/// A line n . (l, f) = c of the top view with the wall's extent t0..t1 along d = (-n.f, n.l).
struct WallLine {
  float nl = 0, nf = 0, c = 0, t0 = 0, t1 = 0;
  float distance(float l, float f) const { return std::abs(nl * l + nf * f - c); }
  float along(float l, float f) const { return -nf * l + nl * f; }
  /// Is the top-view point (l, f) the wall's: within tol of its line, between its ends widened by tol?
  bool holds(float l, float f, float tol) const {
    const float t = along(l, f);
    return distance(l, f) < tol && t >= t0 - tol && t <= t1 + tol;
  }
};

/// Refits `line` to its inliers (least squares in the top view: the points' principal direction
/// through their centroid). A line through two noisy points of a long wall leaves its far part
/// outside the tolerance.
void refit(const std::vector<TopPoint>& sample, float tol, WallLine& line) {
  double n = 0, sl = 0, sf = 0, sll = 0, sff = 0, slf = 0;
  for (const TopPoint& p : sample) {
    if (line.distance(p.l, p.f) >= tol) continue;
    n += 1, sl += p.l, sf += p.f, sll += p.l * p.l, sff += p.f * p.f, slf += p.l * p.f;
  }
  if (n < 2) return;
  const double ml = sl / n, mf = sf / n;
  const double cll = sll / n - ml * ml, cff = sff / n - mf * mf, clf = slf / n - ml * mf;
  // The direction of largest spread; the normal is across it.
  const double angle = 0.5 * std::atan2(2.0 * clf, cll - cff);
  line.nl = static_cast<float>(-std::sin(angle));
  line.nf = static_cast<float>(std::cos(angle));
  line.c = static_cast<float>(line.nl * ml + line.nf * mf);
}

std::size_t count_inliers(const std::vector<TopPoint>& sample, float tol, const WallLine& line) {
  std::size_t inliers = 0;
  for (const TopPoint& p : sample) inliers += line.distance(p.l, p.f) < tol ? 1 : 0;
  return inliers;
}

/// Is `line` a wall? Its inliers, in kBinM slices along it, are a surface: the slices at least
/// wall_min_height_m tall (their lowest to highest inlier) cover at least wall_min_width_m of one
/// run of slices along the line (gaps under kMaxRunGapM); the slices that are not tall (the strip
/// over a box before the wall, the near end cut by the image) belong to the run but do not count.
/// A trunk with its branch has one tall slice, however long the branch. A run whose end nearer
/// the camera reaches the image's left or right side is a wall cut by it (it goes on out of view
/// towards the wearer): its slices at least wall_cut_min_height_m tall need cover only
/// wall_cut_min_width_m (`by_cut` says so). t0, t1 are set to the run's ends.
bool wall_extent(const std::vector<TopPoint>& sample, float tol, const ObstacleConfig& config, WallLine& line,
                 std::vector<float>& along, std::vector<float>& heights, std::vector<std::uint8_t>& sides,
                 bool& by_cut) {
  along.clear();
  heights.clear();
  sides.clear();
  float t_min = std::numeric_limits<float>::max(), t_max = std::numeric_limits<float>::lowest();
  for (const TopPoint& p : sample) {
    if (line.distance(p.l, p.f) >= tol) continue;
    along.push_back(line.along(p.l, p.f));
    heights.push_back(p.h);
    sides.push_back(p.at_side ? 1 : 0);
    t_min = std::min(t_min, along.back());
    t_max = std::max(t_max, along.back());
  }
  by_cut = false;
  if (along.size() < 2) return false;
  const int bins = std::min(kMaxBins, static_cast<int>((t_max - t_min) / kBinM) + 1);
  struct Slice {
    int n = 0;
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    bool at_side = false;
  };
  std::vector<Slice> slices(static_cast<std::size_t>(bins));
  for (std::size_t k = 0; k < along.size(); ++k) {
    Slice& s =
        slices[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((along[k] - t_min) / kBinM)))];
    ++s.n;
    s.lo = std::min(s.lo, heights[k]);
    s.hi = std::max(s.hi, heights[k]);
    s.at_side = s.at_side || sides[k] != 0;
  }
  const int max_gap = static_cast<int>(kMaxRunGapM / kBinM);
  // The best run (most tall slices) of those wide enough: wall_min_width_m of tall slices, or, cut
  // by the image's side, wall_cut_min_width_m of adjacent slices wall_cut_min_height_m tall (one
  // surface, not two trees or people a gap apart on one line).
  int best_first = -1, best_last = -1, best_tall = 0;
  int first = -1, tall = 0, cut_tall = 0, cut_stretch = 0, last_occupied = -1;
  const auto point_at = [&](float t) {
    return Eigen::Vector2f(line.c * line.nl - t * line.nf, line.c * line.nf + t * line.nl);
  };
  // Cut: a slice at the image's side within max_gap + 1 slices of the run's end nearer the camera
  // (the wall goes on out of view towards the wearer; a line across the path that ends at the
  // image's side far off, over the wall beside it, is no cut wall).
  const auto cut_at_near_end = [&] {
    const float t_first = t_min + static_cast<float>(first) * kBinM,
                t_last = t_min + static_cast<float>(last_occupied + 1) * kBinM;
    const bool first_nearer = point_at(t_first).norm() <= point_at(t_last).norm();
    for (int k = 0; k <= max_gap + 1; ++k) {
      const int b = first_nearer ? first + k : last_occupied - k;
      if (b < first || b > last_occupied) break;
      if (slices[static_cast<std::size_t>(b)].at_side) return true;
    }
    return false;
  };
  const auto close_run = [&] {
    if (first < 0) return;
    const bool wide =
        static_cast<float>(tall) * kBinM >= config.wall_min_width_m ||
        (static_cast<float>(cut_tall) * kBinM >= config.wall_cut_min_width_m && cut_at_near_end());
    if (wide && tall > best_tall) best_first = first, best_last = last_occupied, best_tall = tall;
    if (wide && tall == best_tall && first == best_first)
      by_cut = static_cast<float>(tall) * kBinM < config.wall_min_width_m;
  };
  for (int b = 0; b < bins; ++b) {
    const Slice& s = slices[static_cast<std::size_t>(b)];
    if (s.n == 0) continue;
    if (last_occupied < 0 || b - last_occupied - 1 > max_gap)
      close_run(), first = b, tall = 0, cut_tall = 0, cut_stretch = 0;
    if (b != last_occupied + 1) cut_stretch = 0;
    last_occupied = b;
    if (s.n >= 2 && s.hi - s.lo >= config.wall_min_height_m) ++tall;
    cut_stretch = s.n >= 2 && s.hi - s.lo >= config.wall_cut_min_height_m ? cut_stretch + 1 : 0;
    cut_tall = std::max(cut_tall, cut_stretch);
  }
  close_run();
  if (best_first < 0) return false;
  line.t0 = t_min + static_cast<float>(best_first) * kBinM;
  line.t1 = t_min + static_cast<float>(best_last + 1) * kBinM;
  // Seen across the line of sight: the depth smear of a pole along its viewing ray is a tall,
  // wide "surface" in the top view that covers next to no width of the view.
  const Eigen::Vector2f a = point_at(line.t0), b = point_at(line.t1);
  const float across =
      std::abs(a.x() * b.y() - a.y() * b.x()) / std::max(1e-3f, 0.5f * (a.norm() + b.norm()));
  return across >= config.wall_min_view_width_m;
}

/// The top of a wall (its highest point) in each kBinM slice along it, tol beyond its ends: what
/// is seen over the wall, or through a gap in it (a slice without its points), is not behind it.
class SliceTops {
 public:
  SliceTops(const WallLine& w, float tol)
      : start_(w.t0 - tol),
        top_(static_cast<std::size_t>(
                 std::clamp(static_cast<int>((w.t1 - w.t0 + 2 * tol) / kBinM) + 1, 1, kMaxBins)),
             std::numeric_limits<float>::lowest()) {}
  void add(float t, float h) {
    const int b = bin(t);
    if (b >= 0) top_[static_cast<std::size_t>(b)] = std::max(top_[static_cast<std::size_t>(b)], h);
  }
  bool covers(float t, float h) const {
    const int b = bin(t);
    return b >= 0 && h <= top_[static_cast<std::size_t>(b)];
  }

 private:
  int bin(float t) const {
    const float x = (t - start_) / kBinM;
    return x >= 0 && x < static_cast<float>(top_.size()) ? static_cast<int>(x) : -1;
  }
  float start_;
  std::vector<float> top_;
};

/// Is the top-view point (l, f), h above the ground, behind the wall `w` as the camera (the
/// heading frame's origin) sees it: its viewing ray crosses the wall's line where the wall stands
/// at least as high as h (`tops`), and it lies less than max_depth_m beyond the line? The wall is
/// opaque: such a point is no surface of its own, but the wall's, put behind it by the depth noise
/// of stereo.
bool hidden_behind(const WallLine& w, const SliceTops& tops, float l, float f, float h, float max_depth_m) {
  const float n_dot = w.nl * l + w.nf * f;  // the ray s * (l, f) meets the line at s = c / n_dot
  if (std::abs(n_dot) < 1e-6f) return false;
  const float s = w.c / n_dot;
  if (!(s > 0.0f && s < 1.0f) || w.distance(l, f) >= max_depth_m) return false;
  return tops.covers(s * w.along(l, f), h);
}

}  // namespace

WallPoints extract_walls(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                         const ObstacleConfig& config, const std::vector<WallEnds>& prior) {
  const auto& pts = *ctx.points;
  WallPoints out;
  out.point_wall.assign(pts.size(), -1);
  out.hidden.assign(pts.size(), 0);
  if (!ctx.ground || ctx.height.size() != pts.size()) return out;
  const Eigen::Vector3f right = ctx.ground->right.cast<float>(), forward = ctx.ground->forward.cast<float>();
  std::size_t candidates = 0;
  for (std::uint8_t s : selected) candidates += s;
  if (candidates < 2) return out;
  const std::size_t stride = std::max<std::size_t>(1, candidates / kMaxSamples);
  std::vector<TopPoint> sample;
  std::size_t seen = 0;
  const int side_px = config.wall_cut_side_px, width_px = ctx.geometry.size.width;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (selected[i] == 0 || seen++ % stride != 0) continue;
    const int u = pts[i].pixel.x;
    sample.push_back({right.dot(pts[i].p_cam), forward.dot(pts[i].p_cam), ctx.height[i],
                      width_px > 0 && (u < side_px || u >= width_px - side_px)});
  }
  const float tol = config.wall_inlier_m;
  std::minstd_rand rng(1);  // deterministic: the same frame gives the same walls
  std::vector<WallLine> walls;
  std::vector<float> along, heights;
  std::vector<std::uint8_t> sides;
  std::vector<std::pair<std::size_t, WallLine>> lines;
  std::vector<WallLine> checked;
  while (static_cast<int>(walls.size()) < kMaxWalls && sample.size() >= 2) {
    std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
    lines.clear();
    for (int it = 0; it < kIterations; ++it) {
      const TopPoint &a = sample[pick(rng)], &b = sample[pick(rng)];
      const float dl = b.l - a.l, df = b.f - a.f, len = std::hypot(dl, df);
      if (len < kMinPairDistanceM) continue;
      WallLine line{df / len, -dl / len, 0, 0, 0};
      line.c = line.nl * a.l + line.nf * a.f;
      refit(sample, tol, line);
      lines.emplace_back(count_inliers(sample, tol, line), line);
    }
    // The previous frame's walls, moved into this frame, are checked first, whatever their support
    // beside the random lines: a wall does not vanish between two frames, while the faces of the
    // boxes before it may outnumber its points in the sample (street, dev seed 31: the wall beside
    // the path was not among the best supported lines in 4 frames and went into a cluster with
    // the box and the sign before it).
    const std::size_t random_lines = lines.size();
    for (const WallEnds& e : prior) {
      const float al = right.dot(e.first), af = forward.dot(e.first);
      const float dl = right.dot(e.second) - al, df = forward.dot(e.second) - af, len = std::hypot(dl, df);
      if (len < kMinPairDistanceM) continue;
      WallLine line{df / len, -dl / len, 0, 0, 0};
      line.c = line.nl * al + line.nf * af;
      refit(sample, tol, line);
      lines.emplace_back(count_inliers(sample, tol, line), line);
    }
    // The best supported distinct lines in turn: the first that is a wall (the plane of a sign or
    // of a box's face may have more points than a dark wall; refitted, many candidates settle on
    // it: one check for all of them).
    const auto by_support = [](const auto& a, const auto& b) { return a.first > b.first; };
    const auto prior_begin = lines.begin() + static_cast<std::ptrdiff_t>(random_lines);
    std::sort(lines.begin(), prior_begin, by_support);
    std::sort(prior_begin, lines.end(), by_support);
    std::rotate(lines.begin(), prior_begin, lines.end());
    const std::size_t prior_lines = lines.size() - random_lines;
    std::optional<WallLine> found;
    checked.clear();
    std::size_t checked_random = 0;
    for (std::size_t k = 0; k < lines.size() && checked_random < kCheckedLines && !found; ++k) {
      WallLine line = lines[k].second;
      const bool duplicate = std::any_of(checked.begin(), checked.end(), [&](const WallLine& o) {
        return std::abs(o.nl * line.nl + o.nf * line.nf) > kSameLineCos && std::abs(o.c - line.c) < tol;
      });
      if (duplicate) continue;
      checked.push_back(line);
      checked_random += k >= prior_lines ? 1 : 0;
      bool by_cut = false;
      if (!wall_extent(sample, tol, config, line, along, heights, sides, by_cut)) continue;
      // A cut wall along one found (the near strip of the same wall its line missed, a depth smear
      // behind it) is that wall, no second one.
      const float tm = 0.5f * (line.t0 + line.t1);
      const float ml = line.c * line.nl - tm * line.nf, mf = line.c * line.nf + tm * line.nl;
      const float cos_apart = std::cos(config.wall_cut_apart_deg * std::numbers::pi_v<float> / 180.0f);
      if (by_cut && std::any_of(walls.begin(), walls.end(), [&](const WallLine& w) {
            return std::abs(w.nl * line.nl + w.nf * line.nf) >= cos_apart &&
                   w.distance(ml, mf) < config.wall_cut_apart_m;
          }))
        continue;
      found = line;
    }
    if (!found) break;
    const WallLine best = *found;
    walls.push_back(best);
    const auto on_best = [&](const TopPoint& p) { return best.holds(p.l, p.f, tol); };
    // Its points, and what it hides (no second wall from its fringe behind it).
    SliceTops best_tops(best, tol);
    for (const TopPoint& p : sample) {
      if (on_best(p)) best_tops.add(best.along(p.l, p.f), p.h);
    }
    std::erase_if(sample, [&](const TopPoint& p) {
      return on_best(p) || (config.wall_occluded_depth_m > 0 &&
                            hidden_behind(best, best_tops, p.l, p.f, p.h, config.wall_occluded_depth_m));
    });
  }
  out.count = static_cast<int>(walls.size());
  if (walls.empty()) return out;
  const Eigen::Vector3f up = ctx.ground->up.cast<float>();
  const float lift = 1.0f - static_cast<float>(ctx.ground->d);  // 1 m above the ground
  for (const WallLine& w : walls) {
    const auto at = [&](float t) {
      return (w.c * w.nl - t * w.nf) * right + (w.c * w.nf + t * w.nl) * forward + lift * up;
    };
    out.ends.emplace_back(at(w.t0), at(w.t1));
  }
  std::vector<SliceTops> tops;
  for (const WallLine& w : walls) tops.emplace_back(w, tol);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (selected[i] == 0) continue;
    const float l = right.dot(pts[i].p_cam), f = forward.dot(pts[i].p_cam);
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].holds(l, f, tol)) {
        out.point_wall[i] = static_cast<int>(w);
        tops[w].add(walls[w].along(l, f), ctx.height[i]);
        break;
      }
    }
  }
  if (config.wall_occluded_depth_m > 0) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (selected[i] == 0 || out.point_wall[i] >= 0) continue;
      const float l = right.dot(pts[i].p_cam), f = forward.dot(pts[i].p_cam);
      for (std::size_t w = 0; w < walls.size(); ++w) {
        if (!hidden_behind(walls[w], tops[w], l, f, ctx.height[i], config.wall_occluded_depth_m)) continue;
        out.hidden[i] = 1;
        break;
      }
    }
  }
  return out;
}

}  // namespace sov::segmentation

#include "object_properties.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <Eigen/Eigenvalues>

namespace sov::segmentation {
namespace {

constexpr std::size_t kMaxStatisticsPoints = 2000;

/// The values at the low and high quantile q and 1 - q of `v` (reordered), nearest rank.
std::pair<float, float> quantile_range(std::vector<float>& v, float q) {
  const std::size_t n = v.size();
  const auto lo = static_cast<std::size_t>(std::floor(q * static_cast<float>(n - 1)));
  const auto hi = static_cast<std::size_t>(std::ceil((1.0f - q) * static_cast<float>(n - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
  const float a = v[lo];
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(hi), v.end());
  return {a, v[hi]};
}

float quantile(std::vector<float>& v, float q) {
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<float>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Does the vertical surface of the points `members` along the horizontal direction `along`
/// (through `mean`) go on out of view? Its points in 0.2 m slices along it (as wall_planes.h): a run
/// of adjacent slices at least wall_cut_min_height_m tall covers wall_cut_min_width_m, and an end
/// of that run, its slices solid (wall_cut_min_slice_share), reaches the edge of what is seen: within
/// wall_cut_side_px of the image's left or right side at its end nearer the camera (the wall beside the path
/// goes on towards the wearer), or, at either end, within wall_view_margin_m of the VOI's side or far end
/// (`voi`: the wall beside the path seen past the people or boxes before it, in the VOI only where the
/// heading brings it within the VOI's half width).
bool cut_by_view(const FrameContext& ctx, const std::vector<int>& members, const Eigen::Vector3f& along,
                 const ObstacleConfig& config, const SceneVolume* voi) {
  constexpr float kSliceM = 0.2f;
  constexpr int kMaxSlices = 64;
  const auto& pts = *ctx.points;
  if (!ctx.ground || ctx.height.size() != pts.size() || members.size() < 2) return false;
  float t_min = std::numeric_limits<float>::max(), t_max = std::numeric_limits<float>::lowest();
  for (int i : members) {
    const float t = along.dot(pts[static_cast<std::size_t>(i)].p_cam);
    t_min = std::min(t_min, t), t_max = std::max(t_max, t);
  }
  const int slices = std::min(kMaxSlices, static_cast<int>((t_max - t_min) / kSliceM) + 1);
  struct Slice {
    int n = 0;
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    bool at_side = false;
    float range = 0, lateral = 0, ahead = 0;  ///< sums: distance from the camera, |lateral|, forward
  };
  std::vector<Slice> s(static_cast<std::size_t>(slices));
  const Eigen::Vector3f right = ctx.ground->right.cast<float>(), forward = ctx.ground->forward.cast<float>();
  const int width_px = ctx.geometry.size.width, side_px = config.wall_cut_side_px;
  const float margin = config.wall_view_margin_m;
  for (int i : members) {
    const fusion::SegmentationPoint& p = pts[static_cast<std::size_t>(i)];
    const int b = std::min(slices - 1, static_cast<int>((along.dot(p.p_cam) - t_min) / kSliceM));
    Slice& x = s[static_cast<std::size_t>(b)];
    const float h = ctx.height[static_cast<std::size_t>(i)];
    ++x.n, x.lo = std::min(x.lo, h), x.hi = std::max(x.hi, h), x.range += p.p_cam.norm();
    x.at_side = x.at_side || (width_px > 0 && (p.pixel.x < side_px || p.pixel.x >= width_px - side_px));
    x.lateral += std::abs(right.dot(p.p_cam)), x.ahead += forward.dot(p.p_cam);
  }
  // A slice at the VOI's side or far end: its points' mean position within the margin of it.
  const auto at_voi = [&](const Slice& x) {
    const auto n = static_cast<float>(x.n);
    return voi != nullptr && (x.lateral / n >= static_cast<float>(voi->half_width_m) - margin ||
                              x.ahead / n >= static_cast<float>(voi->forward_m) - margin);
  };
  // A tall slice is solid: at least wall_cut_min_slice_share of the points of the fullest tall
  // slice (the halo of stereo fattening beside a trunk, at its depth, is tall but sparse).
  const auto is_tall = [&](const Slice& x) {
    return x.n >= 2 && x.hi - x.lo >= config.wall_cut_min_height_m;
  };
  int fullest = 0;
  for (const Slice& x : s) fullest = is_tall(x) ? std::max(fullest, x.n) : fullest;
  const float min_n = config.wall_cut_min_slice_share * static_cast<float>(fullest);
  int first = -1;
  for (int b = 0; b <= slices; ++b) {
    const bool tall = b < slices && is_tall(s[static_cast<std::size_t>(b)]) &&
                      static_cast<float>(s[static_cast<std::size_t>(b)].n) >= min_n;
    if (tall && first < 0) first = b;
    if (tall || first < 0) continue;
    const int last = b - 1;
    if (static_cast<float>(last - first + 1) * kSliceM >= config.wall_cut_min_width_m) {
      const Slice &a = s[static_cast<std::size_t>(first)], &z = s[static_cast<std::size_t>(last)];
      const Slice& nearer = a.range / static_cast<float>(a.n) <= z.range / static_cast<float>(z.n) ? a : z;
      if (nearer.at_side || at_voi(a) || at_voi(z)) return true;
    }
    first = -1;
  }
  return false;
}

/// Wall: the best-fit plane of the points within wall_max_tilt_deg of vertical (its normal
/// horizontal), their RMS distance to it at most wall_max_thickness_m, and their extent along it
/// at least wall_min_width_m horizontally and wall_min_height_m vertically, or, narrower, a
/// static surface cut by the edge of the view (cut_by_view).
bool is_wall(const FrameContext& ctx, const std::vector<int>& members, const ObstacleConfig& config,
             std::vector<float>& scratch, const SceneVolume* voi, bool dynamic) {
  const auto& pts = *ctx.points;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : members) mean += pts[static_cast<std::size_t>(i)].p_cam.cast<double>();
  mean /= static_cast<double>(members.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : members) {
    const Eigen::Vector3d d = pts[static_cast<std::size_t>(i)].p_cam.cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(members.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);  // smallest eigenvalue
  const Eigen::Vector3d up = ctx.ground ? ctx.ground->up : Eigen::Vector3d(0, -1, 0);
  if (std::abs(normal.dot(up)) > std::sin(config.wall_max_tilt_deg * std::numbers::pi / 180.0)) return false;
  if (std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > config.wall_max_thickness_m) return false;
  const Eigen::Vector3f along = up.cross(normal).normalized().cast<float>();
  const Eigen::Vector3f upf = up.cast<float>();
  scratch.clear();
  for (int i : members) scratch.push_back(along.dot(pts[static_cast<std::size_t>(i)].p_cam));
  const auto [w0, w1] = quantile_range(scratch, config.extent_percentile);
  // Seen across the line of sight over wall_min_view_width_m (wall_planes.h): not the depth smear
  // of a pole along its viewing ray.
  const Eigen::Vector3d along_d = along.cast<double>();
  const Eigen::Vector3d mid = mean - along_d.dot(mean) * along_d - up.dot(mean) * up;
  const Eigen::Vector3d end0 = mid + static_cast<double>(w0) * along_d,
                        end1 = mid + static_cast<double>(w1) * along_d;
  const double across = end0.cross(end1).norm() / std::max(1e-3, 0.5 * (end0.norm() + end1.norm()));
  if (across < config.wall_min_view_width_m) return false;
  // A moving surface is no wall to follow (people crossing side by side, a person and the halo of
  // stereo fattening beside them).
  if (w1 - w0 < config.wall_min_width_m) return !dynamic && cut_by_view(ctx, members, along, config, voi);
  scratch.clear();
  for (int i : members) scratch.push_back(upf.dot(pts[static_cast<std::size_t>(i)].p_cam));
  const auto [h0, h1] = quantile_range(scratch, config.extent_percentile);
  return h1 - h0 >= config.wall_min_height_m;
}

std::vector<int> even_subsample(const std::vector<int>& members) {
  const std::size_t stride = std::max<std::size_t>(1, members.size() / kMaxStatisticsPoints);
  std::vector<int> sampled;
  sampled.reserve(members.size() / stride + 1);
  for (std::size_t k = 0; k < members.size(); k += stride) sampled.push_back(members[k]);
  return sampled;
}

/// Image box of the blocks the points stand for (paint_point's 2 px block: pixel - 1 .. pixel),
/// over the same robust range as the 3-D box (from `sampled`): a few stray points (a halo of
/// stereo fattening, a wrong superpixel) must not stretch it.
std::array<double, 4> robust_image_box(const FrameContext& ctx, const std::vector<int>& members,
                                       const std::vector<int>& sampled, const ObstacleConfig& config,
                                       std::vector<float>& scratch) {
  const auto& pts = *ctx.points;
  int u0 = ctx.geometry.size.width, v0 = ctx.geometry.size.height, u1 = 0, v1 = 0;
  if (config.extent_percentile > 0 && sampled.size() >= 20) {
    scratch.clear();
    for (int i : sampled) scratch.push_back(static_cast<float>(pts[static_cast<std::size_t>(i)].pixel.x));
    const auto [ul, uh] = quantile_range(scratch, config.extent_percentile);
    scratch.clear();
    for (int i : sampled) scratch.push_back(static_cast<float>(pts[static_cast<std::size_t>(i)].pixel.y));
    const auto [vl, vh] = quantile_range(scratch, config.extent_percentile);
    u0 = static_cast<int>(ul) - 1, u1 = static_cast<int>(uh) + 1, v0 = static_cast<int>(vl) - 1,
    v1 = static_cast<int>(vh) + 1;
  } else {
    for (int i : members) {
      const fusion::SegmentationPoint& p = pts[static_cast<std::size_t>(i)];
      u0 = std::min(u0, p.pixel.x - 1);
      v0 = std::min(v0, p.pixel.y - 1);
      u1 = std::max(u1, p.pixel.x + 1);
      v1 = std::max(v1, p.pixel.y + 1);
    }
  }
  return {static_cast<double>(std::max(0, u0)), static_cast<double>(std::max(0, v0)),
          static_cast<double>(std::min(ctx.geometry.size.width, u1)),
          static_cast<double>(std::min(ctx.geometry.size.height, v1))};
}

}  // namespace

double image_fill(const FrameContext& ctx, const std::vector<int>& members, const ObstacleConfig& config,
                  std::vector<float>& scratch) {
  if (members.empty()) return 0.0;
  const std::array<double, 4> b = robust_image_box(ctx, members, even_subsample(members), config, scratch);
  return fill_of_box(b, members.size());
}

void keep_dense_rows(const FrameContext& ctx, std::vector<int>& members, const ObstacleConfig& config,
                     std::vector<float>& scratch) {
  constexpr int kRowPx = 2;                                          // a block row of the fused model
  const int smooth = std::max(0, config.head_height_fill_rows / 2);  // rows each side
  if (members.size() < 2) return;
  const auto& pts = *ctx.points;
  const std::array<double, 4> b = robust_image_box(ctx, members, even_subsample(members), config, scratch);
  const double width = b[2] - b[0];
  if (!(width > 0)) return;
  int v_lo = std::numeric_limits<int>::max(), v_hi = std::numeric_limits<int>::min();
  for (int i : members) {
    v_lo = std::min(v_lo, pts[static_cast<std::size_t>(i)].pixel.y);
    v_hi = std::max(v_hi, pts[static_cast<std::size_t>(i)].pixel.y);
  }
  const int rows = (v_hi - v_lo) / kRowPx + 1;
  std::vector<int> count(static_cast<std::size_t>(rows), 0);
  for (int i : members)
    ++count[static_cast<std::size_t>((pts[static_cast<std::size_t>(i)].pixel.y - v_lo) / kRowPx)];
  // Each point stands for a kRowPx x kRowPx block: a block row of the box holds width / kRowPx.
  const auto fill = [&](int r) {
    int k = 0, n = 0;
    for (int q = std::max(0, r - smooth); q <= std::min(rows - 1, r + smooth); ++q, ++n)
      k += count[static_cast<std::size_t>(q)];
    return kRowPx * static_cast<double>(k) / n / width;
  };
  int lo = 0, hi = rows - 1;
  while (lo <= hi && fill(lo) < config.head_height_min_fill) ++lo;
  while (hi >= lo && fill(hi) < config.head_height_min_fill) --hi;
  if (lo > hi || (lo == 0 && hi == rows - 1)) return;
  std::erase_if(members, [&](int i) {
    const int r = (pts[static_cast<std::size_t>(i)].pixel.y - v_lo) / kRowPx;
    return r < lo || r > hi;
  });
}

void trim_sparse_columns(const FrameContext& ctx, const std::vector<int>& members,
                         const ObstacleConfig& config, scene::SceneObject& object) {
  constexpr int kColumnPx = 2;  // a block column of the fused model
  const int u0 = static_cast<int>(object.bbox[0]), u1 = static_cast<int>(object.bbox[2]);
  const int columns = (u1 - u0 + kColumnPx - 1) / kColumnPx;
  if (columns < 2 || members.empty()) return;
  const auto& pts = *ctx.points;
  std::vector<int> count(static_cast<std::size_t>(columns), 0);
  for (int i : members) {
    const int c = (pts[static_cast<std::size_t>(i)].pixel.x - u0) / kColumnPx;
    if (c >= 0 && c < columns) ++count[static_cast<std::size_t>(c)];
  }
  std::vector<int> sorted = count;
  const auto k = static_cast<std::size_t>(std::clamp(config.box_column_reference, 0.0f, 1.0f) *
                                          static_cast<float>(columns - 1));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
  const double bar = config.box_min_column_share * sorted[k];
  int lo = 0, hi = columns - 1;
  while (lo < hi && count[static_cast<std::size_t>(lo)] < bar) ++lo;
  while (hi > lo && count[static_cast<std::size_t>(hi)] < bar) --hi;
  object.bbox[0] = u0 + kColumnPx * lo;
  object.bbox[2] = std::min(object.bbox[2], static_cast<double>(u0 + kColumnPx * (hi + 1)));
}

double fill_of_box(const std::array<double, 4>& bbox, std::size_t points) {
  constexpr double kBlockPixels = 4.0;  // the fused model's 2x2 block
  const double area = (bbox[2] - bbox[0]) * (bbox[3] - bbox[1]);
  return area > 0 ? kBlockPixels * static_cast<double>(points) / area : 1.0;
}

scene::SceneObject object_from_points(const FrameContext& ctx, const std::vector<int>& members,
                                      const ObstacleConfig& config, std::vector<float>& scratch,
                                      const SceneVolume* voi) {
  scene::SceneObject o;
  if (members.empty()) return o;
  const auto& pts = *ctx.points;
  std::size_t dynamic = 0;
  for (int i : members) dynamic += pts[static_cast<std::size_t>(i)].dynamic ? 1 : 0;
  // The statistics from an even subsample of a large object's points.
  const std::vector<int> sampled = even_subsample(members);
  const std::array<double, 4> box = robust_image_box(ctx, members, sampled, config, scratch);
  for (int k = 0; k < 4; ++k) o.bbox[k] = box[static_cast<std::size_t>(k)];
  for (int k = 0; k < 3; ++k) {
    scratch.clear();
    for (int i : sampled) scratch.push_back(pts[static_cast<std::size_t>(i)].p_cam[k]);
    const auto [lo, hi] = quantile_range(scratch, config.extent_percentile);
    o.center[k] = 0.5 * (lo + hi);
    o.size[k] = hi - lo;
  }
  scratch.clear();
  for (int i : sampled) scratch.push_back(pts[static_cast<std::size_t>(i)].p_cam.norm());
  o.distance_m = quantile(scratch, config.distance_percentile);
  o.azimuth_deg = scene::azimuth_deg_of(o.center[0], o.center[2]);
  o.dynamic = static_cast<float>(dynamic) >= config.dynamic_share * static_cast<float>(members.size());
  if (ctx.ground && ctx.height.size() == pts.size()) {
    scratch.clear();
    for (int i : sampled) scratch.push_back(ctx.height[static_cast<std::size_t>(i)]);
    o.head_height = quantile(scratch, config.extent_percentile) >= config.head_height_lower_m;
  }
  o.object_class = is_wall(ctx, sampled, config, scratch, voi, o.dynamic) ? scene::ObjectClass::kWall
                                                                          : scene::ObjectClass::kObstacle;
  return o;
}

ObjectBox box_of(const scene::SceneObject& object) {
  ObjectBox b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = static_cast<float>(object.center[k] - 0.5 * object.size[k]);
    b.hi[k] = static_cast<float>(object.center[k] + 0.5 * object.size[k]);
  }
  return b;
}

}  // namespace sov::segmentation

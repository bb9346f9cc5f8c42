#include "obstacles.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <tuple>
#include <utility>

#include "object_properties.h"
#include "region_merge.h"
#include "sov/scene/labels.h"
#include "wall_planes.h"

namespace sov::segmentation {
namespace {

/// ctx.previous_labels when it holds an image, else nullptr: tested once a frame, not a point (the
/// test is a call into OpenCV).
const cv::Mat* previous_image(const FrameContext& ctx) {
  return ctx.previous_labels != nullptr && !ctx.previous_labels->empty() ? ctx.previous_labels : nullptr;
}

/// Whether a point was in the previous frame's label image (it existed and was in view): only
/// those can carry a previous label. `previous`: previous_image(ctx).
bool in_previous_image(const cv::Mat* previous, const fusion::SegmentationPoint& p) {
  return previous != nullptr && p.pixel_prev.x >= 0 && p.pixel_prev.y >= 0 &&
         static_cast<int>(p.pixel_prev.x + 0.5f) < previous->cols &&
         static_cast<int>(p.pixel_prev.y + 0.5f) < previous->rows;
}

/// The previous object label a point carried (its label at pixel_prev), 0 none. `previous`:
/// previous_image(ctx).
int previous_label(const cv::Mat* previous, const fusion::SegmentationPoint& p) {
  if (!in_previous_image(previous, p)) return 0;
  const int u = static_cast<int>(p.pixel_prev.x + 0.5f), v = static_cast<int>(p.pixel_prev.y + 0.5f);
  const std::uint16_t label = previous->at<std::uint16_t>(v, u);
  return label == scene::kLabelGround ? 0 : label;
}

/// The dominant previous label of a region's points and its count.
std::pair<int, int> dominant_previous_label(const FrameContext& ctx, const std::vector<int>& members) {
  std::vector<std::pair<int, int>> votes;  // (label, count): a region has few
  const cv::Mat* previous = previous_image(ctx);
  for (int i : members) {
    const int label = previous_label(previous, (*ctx.points)[static_cast<std::size_t>(i)]);
    if (label == 0) continue;
    auto it = std::find_if(votes.begin(), votes.end(), [&](const auto& v) { return v.first == label; });
    if (it == votes.end()) {
      votes.emplace_back(label, 1);
    } else {
      ++it->second;
    }
  }
  std::pair<int, int> best{0, 0};
  for (const auto& v : votes) {
    if (v.second > best.second) best = v;
  }
  return best;
}

/// The share of the points `members` that are dynamic.
double dynamic_share_of(const FrameContext& ctx, const std::vector<int>& members) {
  if (members.empty()) return 0.0;
  const auto moving = std::count_if(members.begin(), members.end(), [&](int i) {
    return (*ctx.points)[static_cast<std::size_t>(i)].dynamic;
  });
  return static_cast<double>(moving) / static_cast<double>(members.size());
}

}  // namespace

double seen_height_m(const FrameContext& ctx, const scene::SceneObject& object) {
  return (object.bbox[3] - object.bbox[1]) * object.center[2] / ctx.geometry.f_px;
}

double seen_width_m(const FrameContext& ctx, const scene::SceneObject& object) {
  return (object.bbox[2] - object.bbox[0]) * object.center[2] / ctx.geometry.f_px;
}

bool cut_by_image_side(const FrameContext& ctx, const scene::SceneObject& object) {
  constexpr double kBlockPx = 2.0;  // the fused model's block
  return object.bbox[0] <= kBlockPx || object.bbox[2] >= ctx.geometry.size.width - kBlockPx;
}

std::vector<int> points_past_far_bound(const FrameContext& ctx, const ObstacleConfig& config,
                                       const SceneVolume& voi) {
  std::vector<int> out;
  const std::size_t n = ctx.points != nullptr ? ctx.points->size() : 0;
  if (!ctx.ground || ctx.height.size() != n) return out;
  const Eigen::Vector3f forward = ctx.ground->forward.cast<float>(), right = ctx.ground->right.cast<float>();
  const auto far = static_cast<float>(voi.forward_m);
  const float reach = far + far_bound_gap_m(config, voi);
  for (std::size_t i = 0; i < n; ++i) {
    if ((i < ctx.is_ground.size() && ctx.is_ground[i] != 0) ||
        !(ctx.height[i] > config.min_height_m && ctx.height[i] <= voi.up_m))
      continue;
    const Eigen::Vector3f& X = (*ctx.points)[i].p_cam;
    const float f = forward.dot(X);
    if (f > far && f <= reach && std::abs(right.dot(X)) <= voi.half_width_m)
      out.push_back(static_cast<int>(i));
  }
  return out;
}

float far_bound_gap_m(const ObstacleConfig& config, const SceneVolume& voi) {
  return config.merge_gap_m + config.merge_gap_per_m * static_cast<float>(voi.forward_m);
}

bool mostly_past_far_bound(const FrameContext& ctx, const std::vector<int>& members,
                           const scene::SceneObject& object, const std::vector<int>& past,
                           const ObstacleConfig& config, const SceneVolume& voi) {
  if (past.empty() || members.empty() || !ctx.ground) return false;
  const Eigen::Vector3f forward = ctx.ground->forward.cast<float>();
  const auto& pts = *ctx.points;
  float deepest = 0;
  for (int i : members) deepest = std::max(deepest, forward.dot(pts[static_cast<std::size_t>(i)].p_cam));
  const float gap = far_bound_gap_m(config, voi);
  if (deepest < static_cast<float>(voi.forward_m) - gap) return false;
  std::size_t beyond = 0;
  for (int i : past) {
    const fusion::SegmentationPoint& p = pts[static_cast<std::size_t>(i)];
    if (p.pixel.x >= object.bbox[0] && p.pixel.x < object.bbox[2] && p.pixel.y >= object.bbox[1] &&
        p.pixel.y < object.bbox[3] && forward.dot(p.p_cam) <= deepest + gap)
      ++beyond;
  }
  return static_cast<double>(beyond) >
         config.far_bound_max_share * static_cast<double>(beyond + members.size());
}

bool unconfirmed_hanging(const FrameContext& ctx, const std::vector<int>& members,
                         const scene::SceneObject& object, const ObstacleConfig& config) {
  if (!object.head_height || members.empty()) return false;
  const auto unconfirmed = std::count_if(members.begin(), members.end(), [&](int i) {
    const fusion::SegmentationPoint& p = (*ctx.points)[static_cast<std::size_t>(i)];
    return !p.dynamic && p.confidence < config.unconfirmed_confidence;
  });
  return 2 * static_cast<std::size_t>(unconfirmed) > members.size();
}

ObstacleSegmenter::ObstacleSegmenter(const ObstacleConfig& config, const SceneVolume& voi)
    : config_(config),
      voi_(voi),
      tracker_(config),
      print_timing_(std::getenv("SOV_OBSTACLES_TIMING") != nullptr) {}

void refine_over_superpixels(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                             const ObstacleConfig& config, int region_count, std::vector<int>& point_region) {
  if (ctx.superpixels.empty() || ctx.superpixel_count <= 0 || region_count <= 0) return;
  const auto& pts = *ctx.points;
  const auto sp_count = static_cast<std::size_t>(ctx.superpixel_count);
  const auto r_count = static_cast<std::size_t>(region_count);
  // Each point's superpixel, looked up once (the three passes below read it; SuperpixelLookup:
  // no division a point).
  const SuperpixelLookup superpixel(ctx);
  std::vector<int> point_sp(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) point_sp[i] = superpixel.of(pts[i].pixel);
  std::vector<int> counts(sp_count * r_count, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (point_region[i] < 0) continue;
    const auto sp = static_cast<std::size_t>(point_sp[i]);
    ++counts[sp * r_count + static_cast<std::size_t>(point_region[i])];
  }
  std::vector<int> dominant(sp_count, -1);
  for (std::size_t sp = 0; sp < sp_count; ++sp) {
    int best = 0;
    for (std::size_t r = 0; r < r_count; ++r) {
      if (counts[sp * r_count + r] > best) {
        best = counts[sp * r_count + r];
        dominant[sp] = static_cast<int>(r);
      }
    }
  }
  // The depth of the dominant region's points on each superpixel (their mean).
  std::vector<double> depth(sp_count, 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto sp = static_cast<std::size_t>(point_sp[i]);
    if (point_region[i] >= 0 && point_region[i] == dominant[sp]) depth[sp] += pts[i].p_cam.z();
  }
  for (std::size_t sp = 0; sp < sp_count; ++sp) {
    if (dominant[sp] >= 0) depth[sp] /= counts[sp * r_count + static_cast<std::size_t>(dominant[sp])];
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (selected[i] == 0) continue;
    const auto sp = static_cast<std::size_t>(point_sp[i]);
    const int d = dominant[sp];
    if (d < 0) continue;
    // A superpixel straddling a depth edge (a sign's lower edge over the wall behind) gives its id
    // only to the points at its dominant region's depth, as near as merge_close_regions joins.
    const double z = pts[i].p_cam.z();
    if (std::abs(z - depth[sp]) < config.merge_gap_m + config.merge_gap_per_m * std::min(z, depth[sp]))
      point_region[i] = d;
  }
}

void drop_sparse_hanging_regions(const FrameContext& ctx, const ObstacleConfig& config,
                                 UDisparityRegions& regions, std::vector<float>& scratch) {
  std::vector<std::vector<int>> members(static_cast<std::size_t>(regions.count));
  for (std::size_t i = 0; i < regions.point_region.size(); ++i) {
    const int r = regions.point_region[i];
    if (r >= 0 && regions.region_hanging[static_cast<std::size_t>(r)] != 0) {
      members[static_cast<std::size_t>(r)].push_back(static_cast<int>(i));
    }
  }
  std::vector<int> all;
  for (std::size_t r = 0; r < members.size(); ++r) {
    if (members[r].empty()) continue;
    all = members[r];
    keep_dense_rows(ctx, members[r], config, scratch);
    const bool drop = image_fill(ctx, members[r], config, scratch) < config.head_height_min_fill;
    // Both lists ascend: what the trim left out, or all of a dropped region, goes.
    auto kept = members[r].begin();
    for (int i : all) {
      if (!drop && kept != members[r].end() && *kept == i) {
        ++kept;
      } else {
        regions.point_region[static_cast<std::size_t>(i)] = -1;
      }
    }
  }
}

ObstacleResult ObstacleSegmenter::process(const FrameContext& ctx, IdAllocator& ids) {
  return assign_ids(find(ctx), ids);
}

ObstacleCandidates ObstacleSegmenter::find(const FrameContext& ctx) {
  const auto start = std::chrono::steady_clock::now();
  ObstacleCandidates found;
  found.T_curr_prev = ctx.T_curr_prev;
  ObstacleResult& out = found.result;
  const std::size_t n = ctx.points ? ctx.points->size() : 0;
  found.points = n;
  out.point_object.assign(n, 0);
  if (n == 0 || !(ctx.geometry.f_px > 0) || !(ctx.geometry.baseline_m > 0)) {
    previous_walls_.clear();  // (assign_ids then tells the tracker of a frame without candidates)
    return found;
  }
  const std::vector<std::uint8_t> selected = select_obstacle_points(ctx, config_, voi_);
  // Walls first; the rest through the U-disparity; the walls' points as regions of their own.
  const Eigen::Isometry3f T = ctx.T_curr_prev.cast<float>();
  for (WallEnds& e : previous_walls_) e = {T * e.first, T * e.second};
  const WallPoints walls = extract_walls(ctx, selected, config_, previous_walls_);
  previous_walls_ = walls.ends;
  const auto t_walls = std::chrono::steady_clock::now();
  // What a wall hides is no object's (its stereo fringe behind it).
  std::vector<std::uint8_t> visible = selected;
  for (std::size_t i = 0; i < walls.hidden.size(); ++i) visible[i] = walls.hidden[i] != 0 ? 0 : visible[i];
  std::vector<std::uint8_t> rest = visible;
  for (std::size_t i = 0; i < n; ++i) rest[i] = walls.point_wall[i] < 0 ? rest[i] : 0;
  UDisparityRegions regions = u_disparity_.segment(ctx, rest, config_);
  for (std::size_t i = 0; i < n; ++i) {
    if (walls.point_wall[i] >= 0) regions.point_region[i] = regions.count + walls.point_wall[i];
  }
  regions.count += walls.count;
  regions.region_hanging.resize(static_cast<std::size_t>(regions.count), 0);
  regions.region_wall.resize(static_cast<std::size_t>(regions.count), 1);
  const auto t_histogram = std::chrono::steady_clock::now();
  const int raw_regions = regions.count;
  drop_sparse_hanging_regions(ctx, config_, regions, scratch_);
  merge_close_regions(ctx, config_, regions);
  const auto t_merge = std::chrono::steady_clock::now();
  if (config_.superpixel_refine)
    refine_over_superpixels(ctx, visible, config_, regions.count, regions.point_region);
  const auto t_refine = std::chrono::steady_clock::now();

  std::vector<std::vector<int>> members(static_cast<std::size_t>(regions.count));
  for (std::size_t i = 0; i < n; ++i) {
    if (regions.point_region[i] >= 0) {
      members[static_cast<std::size_t>(regions.point_region[i])].push_back(static_cast<int>(i));
    }
  }
  std::vector<TrackCandidate>& candidates = found.candidates;
  const std::vector<int> past = points_past_far_bound(ctx, config_, voi_);
  for (std::size_t r = 0; r < members.size(); ++r) {
    // Merged hanging regions bring their halos along: the object is the rows they fill.
    if (regions.region_hanging[r] != 0) keep_dense_rows(ctx, members[r], config_, scratch_);
    if (static_cast<int>(members[r].size()) < config_.min_points) continue;
    scene::SceneObject o = object_from_points(ctx, members[r], config_, scratch_, &voi_);
    // Mostly a wall plane's points: a wall, though what joined it (the strip of a bin before it,
    // a superpixel's points) makes the points' best-fit plane too thick for object_from_points.
    const auto on_plane = std::count_if(members[r].begin(), members[r].end(), [&](int i) {
      return walls.point_wall[static_cast<std::size_t>(i)] >= 0;
    });
    if (2 * static_cast<std::size_t>(on_plane) >= members[r].size())
      o.object_class = scene::ObjectClass::kWall;
    // A merged cluster's end may be a lower object beside a taller one, holding fewer points a
    // column than the cluster's typical column but solid: only a single region's box is trimmed.
    if (o.object_class == scene::ObjectClass::kObstacle && !o.head_height && regions.region_parts[r] == 1)
      trim_sparse_columns(ctx, members[r], config_, o);
    // Nothing hangs in the air and moves (hanging_max_dynamic_share).
    if (o.head_height && dynamic_share_of(ctx, members[r]) > config_.hanging_max_dynamic_share) continue;
    if (o.head_height &&
        (fill_of_box({o.bbox[0], o.bbox[1], o.bbox[2], o.bbox[3]}, members[r].size()) <
             config_.head_height_min_fill ||
         seen_height_m(ctx, o) < config_.head_height_min_height_m ||
         (seen_width_m(ctx, o) < config_.head_height_min_width_m && !cut_by_image_side(ctx, o))))
      continue;
    // A surface fills its image box (scattered points that a merge or a wall's fringe joined do not).
    if (fill_of_box({o.bbox[0], o.bbox[1], o.bbox[2], o.bbox[3]}, members[r].size()) < config_.min_fill)
      continue;
    if (mostly_past_far_bound(ctx, members[r], o, past, config_, voi_)) continue;
    TrackCandidate c;
    c.points = static_cast<int>(members[r].size());
    std::tie(c.previous_id, c.previous_votes) = dominant_previous_label(ctx, members[r]);
    const cv::Mat* previous = previous_image(ctx);
    c.carried = static_cast<int>(std::count_if(members[r].begin(), members[r].end(), [&](int i) {
      return in_previous_image(previous, (*ctx.points)[static_cast<std::size_t>(i)]);
    }));
    c.box = box_of(o);
    c.wall = o.object_class == scene::ObjectClass::kWall;
    candidates.push_back(c);
    found.unconfirmed.push_back(unconfirmed_hanging(ctx, members[r], o, config_) ? 1 : 0);
    out.objects.push_back(o);
    found.members.push_back(std::move(members[r]));
  }
  if (print_timing_) {
    const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const auto end = std::chrono::steady_clock::now();
    const double parts[6] = {ms(start, end),           ms(start, t_walls),    ms(t_walls, t_histogram),
                             ms(t_histogram, t_merge), ms(t_merge, t_refine), ms(t_refine, end)};
    std::copy(std::begin(parts), std::end(parts), std::begin(found.find_ms));
    found.raw_regions = raw_regions;
  }
  return found;
}

ObstacleResult ObstacleSegmenter::assign_ids(ObstacleCandidates found, IdAllocator& ids) {
  const auto start = std::chrono::steady_clock::now();
  ObstacleResult out = std::move(found.result);
  const std::vector<int> object_ids = tracker_.assign(found.candidates, found.T_curr_prev, ids);
  // A hanging object of unconfirmed points is tracked from its first frame, reported from its second.
  std::vector<scene::SceneObject> reported;
  for (std::size_t k = 0; k < found.members.size(); ++k) {
    if (found.unconfirmed[k] != 0 && !tracker_.seen_before(object_ids[k])) continue;
    out.objects[k].id = object_ids[k];
    reported.push_back(out.objects[k]);
    for (int i : found.members[k]) out.point_object[static_cast<std::size_t>(i)] = object_ids[k];
  }
  out.objects = std::move(reported);
  if (print_timing_) {
    const double ids_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double* t = found.find_ms;
    std::fprintf(stderr,
                 "obstacles: %.3f ms (walls %.3f, histogram %.3f, merge %.3f, superpixels %.3f, objects "
                 "%.3f, ids %.3f), %zu points, %d regions, %zu objects\n",
                 t[0] + ids_ms, t[1], t[2], t[3], t[4], t[5], ids_ms, found.points, found.raw_regions,
                 out.objects.size());
  }
  return out;
}

}  // namespace sov::segmentation

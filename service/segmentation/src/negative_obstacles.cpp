#include "negative_obstacles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace sov::segmentation {
namespace {

/// One sample of the disparity grid under the plane.
struct Sample {
  cv::Point2i px;
  Eigen::Vector3f crossing;  ///< P', on the ground plane
  float forward = 0, lateral = 0;
  int cell = 0;
};

/// The camera-frame point on the ground at (forward, lateral) of the heading frame.
Eigen::Vector3f on_ground(const GroundModel& g, float forward, float lateral) {
  return (forward * g.forward + lateral * g.right - g.d * g.up).cast<float>();
}

GroundBox box_of(const GroundModel& g, const Eigen::Vector3f (&corners)[4]) {
  GroundBox b{std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
              std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
  for (const Eigen::Vector3f& c : corners) {
    const Eigen::Vector3d X = c.cast<double>();
    const auto f = static_cast<float>(g.forward.dot(X)), l = static_cast<float>(g.right.dot(X));
    b.f0 = std::min(b.f0, f), b.f1 = std::max(b.f1, f), b.l0 = std::min(b.l0, l), b.l1 = std::max(b.l1, l);
  }
  return b;
}

void merge_into(NegativeCandidate& a, NegativeCandidate&& b) {
  a.box = {std::min(a.box.f0, b.box.f0), std::max(a.box.f1, b.box.f1), std::min(a.box.l0, b.box.l0),
           std::max(a.box.l1, b.box.l1)};
  a.lo = a.lo.cwiseMin(b.lo), a.hi = a.hi.cwiseMax(b.hi);
  a.nearest_m = std::min(a.nearest_m, b.nearest_m);
  a.deep = a.deep || b.deep;
  a.deep_below = a.deep_below || b.deep_below;
  a.u0 = std::min(a.u0, b.u0), a.v0 = std::min(a.v0, b.v0), a.u1 = std::max(a.u1, b.u1),
  a.v1 = std::max(a.v1, b.v1);
  a.pixels.insert(a.pixels.end(), b.pixels.begin(), b.pixels.end());
  a.pts.insert(a.pts.end(), b.pts.begin(), b.pts.end());
}

/// Adds the label pixels of `pixels` (top-left of their step block) with `id`.
void add_pixels(const std::vector<cv::Point2i>& pixels, int step, int id, NegativeResult& out) {
  for (const cv::Point2i& px : pixels) {
    for (int dv = 0; dv < step; ++dv) {
      for (int du = 0; du < step; ++du) out.pixels.push_back({{px.x + du, px.y + dv}, id});
    }
  }
}

scene::SceneObject to_object(const NegativeCandidate& c, int id) {
  scene::SceneObject o;
  o.id = id;
  o.object_class = scene::ObjectClass::kNegative;
  o.bbox[0] = c.u0, o.bbox[1] = c.v0, o.bbox[2] = c.u1, o.bbox[3] = c.v1;
  const Eigen::Vector3f center = (c.lo + c.hi) / 2, size = c.hi - c.lo;
  for (int k = 0; k < 3; ++k) o.center[k] = center[k], o.size[k] = size[k];
  o.distance_m = c.nearest_m;
  o.azimuth_deg = scene::azimuth_deg_of(center.x(), center.z());
  return o;
}

}  // namespace

Projected project_points(const std::vector<Eigen::Vector3f>& pts, const pipeline::RectifiedGeometry& g,
                         int step) {
  Projected out;
  step = std::max(1, step);
  const auto f = static_cast<float>(g.f_px), cx = static_cast<float>(g.cx), cy = static_cast<float>(g.cy);
  for (const Eigen::Vector3f& X : pts) {
    if (X.z() > 0.1f) {
      // The inverse of a sample's ray through its pixel centre (find_negative_candidates).
      const float u = std::floor(f * X.x() / X.z() + cx), v = std::floor(f * X.y() / X.z() + cy);
      if (u >= 0 && v >= 0 && u < static_cast<float>(g.size.width) && v < static_cast<float>(g.size.height)) {
        const int ui = static_cast<int>(u), vi = static_cast<int>(v);
        out.pixels.push_back({ui - ui % step, vi - vi % step});
        out.inside.push_back(X);
        continue;
      }
    }
    out.outside.push_back(X);
  }
  return out;
}

float possible_from_m(const NegativeConfig& config, float camera_height_m) {
  return config.below_m > 0 ? config.possible_hole_width_m * camera_height_m / config.below_m : 0.0f;
}

float deep_below_m(const NegativeConfig& config, float camera_height_m, float range_m) {
  const float limit = range_m > 0 ? config.possible_hole_width_m * camera_height_m / range_m : config.below_m;
  return std::min(config.below_m, limit);
}

float GroundBox::gap(const GroundBox& o) const {
  const float gf = std::max({0.0f, o.f0 - f1, f0 - o.f1}), gl = std::max({0.0f, o.l0 - l1, l0 - o.l1});
  return std::max(gf, gl);
}

std::vector<NegativeCandidate> find_negative_candidates(const cv::Mat& disparity,
                                                        const pipeline::RectifiedGeometry& g,
                                                        const GroundModel& ground,
                                                        const NegativeConfig& config,
                                                        const SceneVolume& voi) {
  std::vector<NegativeCandidate> out;
  if (disparity.empty() || disparity.type() != CV_32FC1 || !(g.f_px > 0) || !(g.baseline_m > 0) ||
      !(ground.d > 0) || !(config.cell_m > 0)) {
    return out;
  }
  const int step = std::max(1, config.pixel_step);
  const int nf = std::max(1, static_cast<int>(std::ceil(voi.forward_m / config.cell_m)));
  const int nl = std::max(1, static_cast<int>(std::ceil(2 * voi.half_width_m / config.cell_m)));
  const float fb = static_cast<float>(g.f_px * g.baseline_m), inv_f = static_cast<float>(1.0 / g.f_px);
  const Eigen::Vector3f up = ground.up.cast<float>(), fwd = ground.forward.cast<float>(),
                        right = ground.right.cast<float>();
  const auto cam_h = static_cast<float>(ground.d);

  // Samples under the plane by more than extent_below_m whose crossing lies in the VOI; the grid
  // counts the deep ones (more than below_m under) and, where they are, the ground seen (within
  // below_m of the plane). A deep sample crosses the plane where its pixel's ground would be, so
  // a hole's cells see no ground (the hole is there), while a patch of ground whose disparity is
  // too small by a pixel or two (weak texture, 3-4 m ahead) keeps most of its samples on the plane
  // in the same cells.
  std::vector<Sample> samples;
  cv::Mat counts = cv::Mat::zeros(nf, nl, CV_32SC1), seen_ground = cv::Mat::zeros(nf, nl, CV_32SC1),
          shallow = cv::Mat::zeros(nf, nl, CV_32SC1), possible = cv::Mat::zeros(nf, nl, CV_32SC1),
          shallow_near = cv::Mat::zeros(nf, nl, CV_32SC1), below = cv::Mat::zeros(nf, nl, CV_32SC1);
  // The sampled grid's points standing above the ground (occluders), and the samples' depths.
  const int grid_rows = (disparity.rows + step - 1) / step, grid_cols = (disparity.cols + step - 1) / step;
  cv::Mat occluder = cv::Mat::zeros(grid_rows, grid_cols, CV_8UC1);
  // Per sample: 2 deep (more than below_m under), 1 possible (more than possible_below_m under,
  // where the geometry lets no hole show below_m), 0 shallower.
  std::vector<std::uint8_t> level;
  const float possible_from = possible_from_m(config, cam_h);
  auto cell_of = [&](float f, float l, int* cf, int* cl) {
    if (f < 0 || f >= voi.forward_m || std::abs(l) >= voi.half_width_m) return false;
    *cf = std::min(nf - 1, static_cast<int>(f / config.cell_m));
    *cl = std::min(nl - 1, static_cast<int>((l + voi.half_width_m) / config.cell_m));
    return true;
  };
  for (int v = 0; v < disparity.rows; v += step) {
    const float* row = disparity.ptr<float>(v);
    const float y = (static_cast<float>(v) + 0.5f - static_cast<float>(g.cy)) * inv_f;
    for (int u = 0; u < disparity.cols; u += step) {
      const float disp = row[u];
      if (!(disp > 0) || static_cast<float>(u) - disp < config.min_match_column_px) continue;
      const float z = fb / disp;
      if (z < 0.3f) continue;
      const Eigen::Vector3f X((static_cast<float>(u) + 0.5f - static_cast<float>(g.cx)) * inv_f * z, y * z,
                              z);
      const float h = up.dot(X) + cam_h;
      if (h > config.occluder_height_m) occluder.at<std::uint8_t>(v / step, u / step) = 255;
      // Under the plane: where the line of sight crosses it (P'), and how deep the sample is for
      // that range (3 deeper than below_m, 2 deep for that range only, 1 possible, 0 shallower).
      Eigen::Vector3f P = X;
      float f = 0, l = 0;
      int lvl = -1;
      if (h < -config.extent_below_m) {
        P = X * (cam_h / (cam_h - h));
        f = fwd.dot(P), l = right.dot(P);
        const float range = std::hypot(f, l);
        lvl = h < -config.below_m                                      ? 3
              : h < -deep_below_m(config, cam_h, range)                ? 2
              : h < -config.possible_below_m && range >= possible_from ? 1
                                                                       : 0;
      }
      int cf = 0, cl = 0;
      if (std::abs(h) <= config.below_m && lvl < 2 && cell_of(fwd.dot(X), right.dot(X), &cf, &cl)) {
        ++seen_ground.at<int>(cf, cl);
      }
      if (lvl < 0 || !cell_of(f, l, &cf, &cl)) continue;
      samples.push_back({{u, v}, P, f, l, cf * nl + cl});
      level.push_back(static_cast<std::uint8_t>(lvl));
    }
  }
  // Samples under the plane near an occluder in the image are no evidence of a hole: the
  // matching spreads disparity across a depth edge (the foreground's over the background, the
  // background's over the foreground's rim), and the ground just behind an obstacle is hidden.
  const int margin = std::max(0, config.occluder_margin_px) / step;
  if (margin > 0) {
    cv::dilate(occluder, occluder,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin + 1, 2 * margin + 1)));
  }
  std::size_t n_kept = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (margin > 0 && occluder.at<std::uint8_t>(s.px.y / step, s.px.x / step) != 0) continue;
    ++(level[i] >= 2 ? counts : shallow).at<int>(s.cell / nl, s.cell % nl);
    if (level[i] == 3) ++below.at<int>(s.cell / nl, s.cell % nl);
    if (level[i] == 1) ++possible.at<int>(s.cell / nl, s.cell % nl);
    if (level[i] == 0 && std::hypot(s.forward, s.lateral) < possible_from) {
      ++shallow_near.at<int>(s.cell / nl, s.cell % nl);
    }
    samples[n_kept++] = s;
  }
  samples.resize(n_kept);
  if (samples.empty()) return out;

  // A cell is a hazard (255) by its deep samples, or a possible one (128) by its deep and
  // possible ones together, against the ground seen there. Nearer than possible_from a hole
  // shows its depth, and a hazard cell's shallower samples under the plane count against its
  // deep ones too (most of the lines of sight crossing there must be deep); a cell whose deep
  // samples are only the tail is a possible one. The floor of a pothole just shallower than
  // below_m hides its near part behind the near rim, so the cells there see no ground at all,
  // only the floor's crossings, whose noisy tail passes below_m: a 0.187 m pothole 2.2-2.7 m
  // ahead on development seed 31 of street, under a plane 0.8 deg off, read 0.20-0.25 m in 5-16
  // of the 20-30 crossings of each cell (1-3 ground), and was confirmed; the 0.214 m one of seed
  // 33 of holes_and_dropoffs keeps enough hazard cells.
  cv::Mat occupied = cv::Mat::zeros(nf, nl, CV_8UC1);
  auto passes = [&](int under, int ground_seen) {
    return under >= std::max(1, config.min_cell_pixels) &&
           static_cast<float>(under) >= config.min_deep_share * static_cast<float>(under + ground_seen);
  };
  for (int i = 0; i < nf * nl; ++i) {
    const int deep = counts.at<int>(i), ground_seen = seen_ground.at<int>(i);
    occupied.at<std::uint8_t>(i) = passes(deep, ground_seen + shallow_near.at<int>(i)) ? 255
                                   : passes(deep + possible.at<int>(i), ground_seen)   ? 128
                                                                                       : 0;
  }
  cv::Mat regions, stats, centroids;
  const int n = cv::connectedComponentsWithStats(occupied, regions, stats, centroids, 8, CV_32S);
  // The regions grow over the cells next to them where the ground seen dips under the plane by
  // less than below_m (most of their samples): the upper part of a pit's far wall, which is all of
  // it the image still sees as the wearer nears its far rim.
  for (int it = 0; it < config.grow_cells; ++it) {
    const cv::Mat before = regions.clone();
    for (int cf = 0; cf < nf; ++cf) {
      for (int cl = 0; cl < nl; ++cl) {
        const int dip = shallow.at<int>(cf, cl);
        if (before.at<int>(cf, cl) != 0 || dip < std::max(1, config.min_cell_pixels) ||
            static_cast<float>(dip) <
                config.min_deep_share * static_cast<float>(seen_ground.at<int>(cf, cl))) {
          continue;
        }
        for (int k = 0; k < 9 && regions.at<int>(cf, cl) == 0; ++k) {
          const int f = cf + k / 3 - 1, l = cl + k % 3 - 1;
          if (f >= 0 && f < nf && l >= 0 && l < nl) regions.at<int>(cf, cl) = before.at<int>(f, l);
        }
      }
    }
  }
  // The regions' deep cells: a region with min_region_cells of them is a deep candidate, one with
  // that many cells in all a possible one; and its cells deep by below_m itself (not only by what
  // a hole can show at their range).
  std::vector<int> deep_cells(n, 0), below_cells(n, 0);
  for (int i = 0; i < nf * nl; ++i) {
    if (occupied.at<std::uint8_t>(i) != 255) continue;
    ++deep_cells[regions.at<int>(i)];
    if (passes(below.at<int>(i), seen_ground.at<int>(i) + shallow_near.at<int>(i)))
      ++below_cells[regions.at<int>(i)];
  }
  std::vector<int> keep(n, -1);  // region -> candidate index
  for (int r = 1; r < n; ++r) {
    if (stats.at<int>(r, cv::CC_STAT_AREA) < config.min_region_cells) continue;
    keep[r] = static_cast<int>(out.size());
    NegativeCandidate c;
    c.box = {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
             std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
    c.lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    c.hi = -c.lo;
    c.nearest_m = std::numeric_limits<float>::max();
    c.u0 = c.v0 = std::numeric_limits<int>::max();
    c.u1 = c.v1 = -1;
    c.deep = deep_cells[r] >= config.min_region_cells;
    c.deep_below = below_cells[r] >= config.min_region_cells;
    out.push_back(std::move(c));
  }
  if (out.empty()) return out;

  // Each sample joins the region of its cell or of a neighbouring cell: the deep samples make
  // the regions, the shallower ones beside them extend the hazard's image box to its rim.
  const int* lab = regions.ptr<int>(0);
  for (const Sample& s : samples) {
    const int cf = s.cell / nl, cl = s.cell % nl;
    int r = lab[s.cell];
    for (int df = -1; df <= 1 && r == 0; ++df) {
      for (int dl = -1; dl <= 1 && r == 0; ++dl) {
        const int f = cf + df, l = cl + dl;
        if (f >= 0 && f < nf && l >= 0 && l < nl) r = lab[f * nl + l];
      }
    }
    if (r == 0 || keep[r] < 0) continue;
    NegativeCandidate& c = out[keep[r]];
    c.box = {std::min(c.box.f0, s.forward), std::max(c.box.f1, s.forward), std::min(c.box.l0, s.lateral),
             std::max(c.box.l1, s.lateral)};
    c.lo = c.lo.cwiseMin(s.crossing), c.hi = c.hi.cwiseMax(s.crossing);
    c.nearest_m = std::min(c.nearest_m, s.crossing.norm());
    c.u0 = std::min(c.u0, s.px.x), c.v0 = std::min(c.v0, s.px.y);
    c.u1 = std::max(c.u1, std::min(disparity.cols, s.px.x + step));
    c.v1 = std::max(c.v1, std::min(disparity.rows, s.px.y + step));
    c.pixels.push_back(s.px);
    c.pts.push_back(s.crossing);
  }
  return out;
}

void NegativeDetector::predict(const FrameContext& ctx) {
  const Eigen::Isometry3f T = ctx.T_curr_prev.cast<float>();
  for (Track& t : tracks_) {
    for (Eigen::Vector3f& c : t.corners) c = T * c;
    for (Eigen::Vector3f& p : t.pts) p = T * p;
  }
}

bool covers_foot_point(const std::vector<Eigen::Vector3f>& pts, const GroundModel& g, float reach_m) {
  const Eigen::Vector3f fwd = g.forward.cast<float>(), right = g.right.cast<float>();
  float f0 = 1e9f, f1 = -1e9f, l0 = 1e9f, l1 = -1e9f, nearest = 1e9f;
  for (const Eigen::Vector3f& X : pts) {
    const float f = fwd.dot(X), l = right.dot(X);
    f0 = std::min(f0, f), f1 = std::max(f1, f), l0 = std::min(l0, l), l1 = std::max(l1, l);
    nearest = std::min(nearest, std::hypot(f, l));
  }
  return f0 <= reach_m && f1 >= -reach_m && l0 <= reach_m && l1 >= -reach_m && nearest <= reach_m;
}

void NegativeDetector::report_unseen(const Track& track, const FrameContext& ctx, NegativeResult& out) const {
  out.blockers.insert(out.blockers.end(), track.pts.begin(), track.pts.end());
  const int step = std::max(1, config_.pixel_step);
  const Projected seen = project_points(track.pts, ctx.geometry, step);
  if (static_cast<int>(seen.inside.size()) <
      std::max(1, config_.min_cell_pixels * config_.min_region_cells)) {
    return;
  }
  NegativeCandidate c;
  c.lo = c.hi = seen.inside.front();
  c.nearest_m = std::numeric_limits<float>::max();
  for (const Eigen::Vector3f& X : seen.inside) {
    c.lo = c.lo.cwiseMin(X), c.hi = c.hi.cwiseMax(X), c.nearest_m = std::min(c.nearest_m, X.norm());
  }
  c.u0 = c.v0 = std::numeric_limits<int>::max();
  c.u1 = c.v1 = -1;
  for (const cv::Point2i& px : seen.pixels) {
    c.u0 = std::min(c.u0, px.x), c.v0 = std::min(c.v0, px.y);
    c.u1 = std::max(c.u1, std::min(ctx.geometry.size.width, px.x + step));
    c.v1 = std::max(c.v1, std::min(ctx.geometry.size.height, px.y + step));
  }
  out.objects.push_back(to_object(c, track.id));
  add_pixels(seen.pixels, step, track.id, out);
}

NegativeResult NegativeDetector::process(const FrameContext& ctx, IdAllocator& ids) {
  NegativeResult out;
  predict(ctx);
  std::vector<NegativeCandidate> candidates;
  if (ctx.ground && ctx.disparity != nullptr) {
    candidates = find_negative_candidates(*ctx.disparity, ctx.geometry, *ctx.ground, config_, voi_);
  }

  // Each candidate joins the track whose moved box is nearest (within match_distance_m); the
  // candidates that join one track are one hazard seen in pieces.
  std::vector<int> track_of(candidates.size(), -1);
  if (ctx.ground) {
    std::vector<GroundBox> boxes;
    for (const Track& t : tracks_) boxes.push_back(box_of(*ctx.ground, t.corners));
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      float best = config_.match_distance_m;
      for (std::size_t t = 0; t < tracks_.size(); ++t) {
        const float gap = candidates[c].box.gap(boxes[t]);
        if (gap < best) best = gap, track_of[c] = static_cast<int>(t);
      }
    }
  }
  std::vector<int> seen(tracks_.size(), -1);  // track -> merged candidate
  std::vector<NegativeCandidate> merged;
  std::vector<Track> fresh;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const int t = track_of[c];
    if (t < 0) {
      fresh.emplace_back();
      seen.push_back(static_cast<int>(merged.size()));
      merged.push_back(std::move(candidates[c]));
    } else if (seen[t] < 0) {
      seen[t] = static_cast<int>(merged.size());
      merged.push_back(std::move(candidates[c]));
    } else {
      merge_into(merged[seen[t]], std::move(candidates[c]));
    }
  }
  tracks_.insert(tracks_.end(), fresh.begin(), fresh.end());

  std::vector<Track> kept;
  const int step = std::max(1, config_.pixel_step);
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track track = tracks_[t];
    if (seen[t] < 0) {
      // Confirmed hazards survive a few frames unseen (passing out of view for a moment, a frame of
      // poor disparity), and longer while they leave the view; unconfirmed candidates a short gap.
      if (track.id == 0) {
        if (++track.missed <= config_.max_confirm_gap_frames) kept.push_back(std::move(track));
        continue;
      }
      if (ctx.ground) {
        const Eigen::Vector3f fwd = ctx.ground->forward.cast<float>();
        std::erase_if(track.pts,
                      [&](const Eigen::Vector3f& X) { return fwd.dot(X) <= -config_.keep_behind_m; });
      }
      if (track.pts.empty()) continue;  // passed by
      const std::size_t inside = project_points(track.pts, ctx.geometry, step).inside.size();
      const bool leaving =
          static_cast<float>(inside) < config_.leaving_view_share * static_cast<float>(track.pts.size());
      ++(leaving ? track.leaving : track.missed);
      if (track.missed <= config_.max_missed_frames && track.leaving <= config_.max_leaving_frames) {
        report_unseen(track, ctx, out);
        kept.push_back(std::move(track));
      }
      continue;
    }
    const NegativeCandidate& c = merged[seen[t]];
    const GroundModel& g = *ctx.ground;
    const auto cam_h = static_cast<float>(g.d);
    const float near_range = std::sqrt(std::max(0.0f, c.nearest_m * c.nearest_m - cam_h * cam_h));
    if (track.missed != 0) track.run = track.run_deep = track.run_range = 0;
    ++track.run;
    track.run_deep += c.deep_below ? 1 : 0;
    track.run_range += c.deep ? 1 : 0;
    track.near_deep_hits += c.deep_below && near_range < possible_from_m(config_, cam_h) ? 1 : 0;
    track.missed = track.leaving = 0;
    track.corners[0] = on_ground(g, c.box.f0, c.box.l0), track.corners[1] = on_ground(g, c.box.f0, c.box.l1);
    track.corners[2] = on_ground(g, c.box.f1, c.box.l1), track.corners[3] = on_ground(g, c.box.f1, c.box.l0);
    // The points seen now, and those of before that have left the image (still there, unseen)
    // while they are ahead of the foot point.
    const Eigen::Vector3f fwd = g.forward.cast<float>();
    const std::vector<Eigen::Vector3f> hidden = project_points(track.pts, ctx.geometry, step).outside;
    track.pts = c.pts;
    for (const Eigen::Vector3f& X : hidden) {
      if (fwd.dot(X) > -config_.keep_behind_m) track.pts.push_back(X);
    }
    // Confirmed when seen deeper than below_m in confirm_frames frames nearer than
    // possible_from_m; or seen in the last confirm_frames frames running, deeper than below_m in
    // two of them; or in the last confirm_run_frames running, deep for its range in one. The
    // frames a hole was only possible in (seen from range, or passing under the image's bottom
    // edge) count when they run on unbroken, as a hole's do while the wearer nears it; a patch of
    // ground read too low now and then breaks off, and one deep for its range only needs the long
    // run. Beyond possible_from_m the deep sightings count only within a run too: there a hole
    // shows below_m only when longer than possible_hole_width_m, and a ground point's height error
    // along the ray grows with the square of its range (2 cm a 0.25 px disparity error at 4.5 m, a
    // plane 0.5 deg off 4 cm more), so stereo flicker reads deep now and then: deep in 3 of 7
    // frames 4.2-4.9 m ahead beside clutter (development seed 32 of cluttered), in 2 of 10 with
    // possible ones between beside boxes (seed 33 of boxes_and_poles), where no hole was.
    const bool run_confirms = (track.run >= config_.confirm_frames && track.run_deep >= 2) ||
                              (track.run >= config_.confirm_run_frames && track.run_range >= 1);
    if (track.id == 0 && (track.near_deep_hits >= config_.confirm_frames || run_confirms)) {
      track.id = ids.next();
    }
    if (track.id == 0)
      out.tentative_blockers.insert(out.tentative_blockers.end(), c.pts.begin(), c.pts.end());
    if (track.id != 0) {
      out.objects.push_back(to_object(c, track.id));
      out.blockers.insert(out.blockers.end(), track.pts.begin(), track.pts.end());
      add_pixels(c.pixels, step, track.id, out);
    }
    kept.push_back(std::move(track));
  }
  tracks_ = std::move(kept);
  if (ctx.ground) {
    for (const Track& t : tracks_) {
      if (t.id != 0 && covers_foot_point(t.pts, *ctx.ground, 2 * config_.cell_m)) out.under_foot = true;
    }
  }
  return out;
}

}  // namespace sov::segmentation

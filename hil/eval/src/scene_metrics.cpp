#include "sov/eval/scene_metrics.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sov/scene/labels.h"

namespace sov::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d normal_of(const scene::GroundPlane& g) {
  return Eigen::Vector3d(g.normal[0], g.normal[1], g.normal[2]);
}

bool has_class(const std::vector<scene::ObjectClass>& classes, scene::ObjectClass c) {
  return std::find(classes.begin(), classes.end(), c) != classes.end();
}

/// The object with its bbox replaced by the box of its VOI pixels.
scene::SceneObject with_box(scene::SceneObject o, const Box& b) {
  o.bbox[0] = b.u0, o.bbox[1] = b.v0, o.bbox[2] = b.u1, o.bbox[3] = b.v1;
  return o;
}

}  // namespace

cv::Mat ground_voi_mask(const cv::Mat& depth_m, double f_px, double cx, double cy,
                        const scene::GroundPlane& ground, const scene::VolumeOfInterest& voi) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat mask = cv::Mat::zeros(depth_m.size(), CV_8UC1);
  const scene::VoiMembership inside(ground, voi);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* zrow = depth_m.ptr<float>(v);
    std::uint8_t* mrow = mask.ptr<std::uint8_t>(v);
    const double yn = (v + 0.5 - cy) / f_px;
    for (int u = 0; u < depth_m.cols; ++u) {
      const double z = zrow[u];
      if (!(z > 0)) continue;
      if (inside.contains(z * (u + 0.5 - cx) / f_px, z * yn, z)) mrow[u] = 255;
    }
  }
  return mask;
}

Box box_of(const scene::SceneObject& object) {
  return Box{object.bbox[0], object.bbox[1], object.bbox[2], object.bbox[3]};
}

double intersection_area(const Box& a, const Box& b) {
  const double w = std::min(a.u1, b.u1) - std::max(a.u0, b.u0);
  const double h = std::min(a.v1, b.v1) - std::max(a.v0, b.v0);
  return w > 0 && h > 0 ? w * h : 0.0;
}

double box_iou(const Box& a, const Box& b) {
  const double inter = intersection_area(a, b);
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double fraction_inside(const Box& a, const Box& b) {
  const double area = a.area();
  return area > 0 ? intersection_area(a, b) / area : 0.0;
}

Box union_box(const Box& a, const Box& b) {
  if (a.area() <= 0) return b;
  if (b.area() <= 0) return a;
  return Box{std::min(a.u0, b.u0), std::min(a.v0, b.v0), std::max(a.u1, b.u1), std::max(a.v1, b.v1)};
}

std::map<int, LabelRegion> label_regions(const cv::Mat& labels, const cv::Mat& mask) {
  CV_Assert(labels.type() == CV_16UC1 && mask.type() == CV_8UC1 && labels.size() == mask.size());
  struct Extent {
    long long n = 0;
    int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  };
  std::map<int, Extent> extents;
  for (int v = 0; v < labels.rows; ++v) {
    const auto* l = labels.ptr<std::uint16_t>(v);
    const auto* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (m[u] == 0 || l[u] == scene::kLabelNone || l[u] == scene::kLabelGround) continue;
      Extent& e = extents[l[u]];
      if (e.n++ == 0) {
        e.u0 = u, e.v0 = v, e.u1 = u + 1, e.v1 = v + 1;
      } else {
        e.u0 = std::min(e.u0, u), e.v0 = std::min(e.v0, v), e.u1 = std::max(e.u1, u + 1),
        e.v1 = std::max(e.v1, v + 1);
      }
    }
  }
  std::map<int, LabelRegion> out;
  for (const auto& [id, e] : extents)
    out[id] = LabelRegion{e.n, Box{1.0 * e.u0, 1.0 * e.v0, 1.0 * e.u1, 1.0 * e.v1}};
  return out;
}

PixelIou ground_pixel_iou(const cv::Mat& ours, const cv::Mat& truth, const cv::Mat& mask) {
  CV_Assert(ours.type() == CV_16UC1 && truth.type() == CV_16UC1 && mask.type() == CV_8UC1);
  CV_Assert(ours.size() == truth.size() && ours.size() == mask.size());
  PixelIou out;
  for (int v = 0; v < ours.rows; ++v) {
    const auto* a = ours.ptr<std::uint16_t>(v);
    const auto* b = truth.ptr<std::uint16_t>(v);
    const auto* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < ours.cols; ++u) {
      if (m[u] == 0) continue;
      const bool x = a[u] == scene::kLabelGround, y = b[u] == scene::kLabelGround;
      out.intersection += x && y ? 1 : 0;
      out.union_pixels += x || y ? 1 : 0;
    }
  }
  return out;
}

PlaneError plane_error(const scene::GroundPlane& ours, const scene::GroundPlane& truth) {
  const Eigen::Vector3d a = normal_of(ours), b = normal_of(truth);
  const double na = a.norm(), nb = b.norm();
  PlaneError e;
  if (!(na > 0) || !(nb > 0)) return PlaneError{180.0, std::abs(ours.d - truth.d)};
  // atan2 of |a x b| and a . b stays exact for small angles, where acos rounds to 0 or NaN.
  e.angle_deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi;
  e.height_m = std::abs(ours.d / na - truth.d / nb);
  return e;
}

std::vector<TruthObject> truth_objects(const scene::SceneFrame& truth,
                                       const std::map<int, LabelRegion>& regions,
                                       const std::vector<scene::ObjectClass>& classes, long long min_pixels) {
  std::vector<TruthObject> out;
  for (const scene::SceneObject& o : truth.objects) {
    if (!has_class(classes, o.object_class)) continue;
    const auto it = regions.find(o.id);
    if (it == regions.end()) continue;
    TruthObject t;
    t.object = with_box(o, it->second.box);
    t.voi_pixels = it->second.pixels;
    t.care = t.voi_pixels >= min_pixels;
    out.push_back(t);
  }
  return out;
}

FrameMatch match_detections(const std::vector<TruthObject>& truth,
                            const std::vector<scene::SceneObject>& detections, const MatchRule& rule) {
  FrameMatch m;
  m.truth_detection.assign(truth.size(), -1);
  m.truth_merged.assign(truth.size(), false);
  m.outcome.assign(detections.size(), DetectionOutcome::kFalsePositive);
  m.detection_merged.assign(detections.size(), false);
  std::vector<bool> decided(detections.size(), false);
  auto decide = [&](std::size_t d, bool cared) {
    m.outcome[d] = cared ? DetectionOutcome::kTruePositive : DetectionOutcome::kDontCare;
    decided[d] = true;
  };

  // Greedy one-to-one: the accepted pairs by decreasing IoU (then share inside), each taken when
  // neither side is taken yet. Ties keep the input order, so the result is deterministic.
  struct Pair {
    double iou, inside;
    std::size_t t, d;
  };
  std::vector<Pair> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const Box tb = box_of(truth[t].object);
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const Box db = box_of(detections[d]);
      const double iou = box_iou(db, tb), inside = fraction_inside(db, tb);
      if (iou >= rule.min_iou || inside >= rule.min_detection_inside) pairs.push_back({iou, inside, t, d});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.iou, a.inside) > std::tie(b.iou, b.inside);
  });
  for (const Pair& p : pairs) {
    if (m.truth_detection[p.t] >= 0 || decided[p.d]) continue;
    m.truth_detection[p.t] = static_cast<int>(p.d);
    decide(p.d, truth[p.t].care);
  }

  // The merge allowance: a deliberately merged cluster of several truth objects. An obstacle taken
  // one-to-one above is a cluster too when it holds truth objects no detection matched: its box
  // fitting the cluster's largest member must not leave the others it holds missed, when a looser
  // box over the same cluster would have recalled them all. A wall matched to a wall is no
  // cluster (the segmentation never merges a wall with what stands before it: an object inside a
  // wall's box that no detection matched is one it missed).
  if (rule.merge_allowance) {
    for (std::size_t d = 0; d < detections.size(); ++d) {
      const Box db = box_of(detections[d]);
      std::vector<std::size_t> held;
      Box around;
      bool cared = false;
      for (std::size_t t = 0; t < truth.size(); ++t) {
        const Box tb = box_of(truth[t].object);
        if (fraction_inside(tb, db) < rule.merge_min_inside) continue;
        held.push_back(t);
        around = union_box(around, tb);
        cared = cared || truth[t].care;
      }
      if (held.size() < 2 || box_iou(db, around) < rule.min_iou) continue;
      if (decided[d]) {
        if (detections[d].object_class == scene::ObjectClass::kWall) continue;
        const bool recalls =
            std::any_of(held.begin(), held.end(), [&](std::size_t t) { return m.truth_detection[t] < 0; });
        // Every object it holds has its own match: a one-to-one match only. (Its own truth object
        // is among those it holds: IoU >= 0.5 puts at least half of that box inside.)
        if (!recalls) continue;
      }
      decide(d, cared);
      m.detection_merged[d] = true;
      for (std::size_t t : held) {
        if (m.truth_detection[t] >= 0) continue;
        m.truth_detection[t] = static_cast<int>(d);
        m.truth_merged[t] = true;
      }
    }
  }

  // The rest: "don't care" when it lies best on a "don't care" truth object, else a false positive.
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (decided[d]) continue;
    const Box db = box_of(detections[d]);
    double best = 0;
    bool best_cared = true;
    for (const TruthObject& t : truth) {
      const Box tb = box_of(t.object);
      const double overlap = std::max(box_iou(db, tb), fraction_inside(db, tb));
      if (overlap > best) best = overlap, best_cared = t.care;
    }
    m.outcome[d] = best > 0 && !best_cared ? DetectionOutcome::kDontCare : DetectionOutcome::kFalsePositive;
  }
  return m;
}

void DetectionCounts::add(const DetectionCounts& o) {
  truth += o.truth;
  recalled += o.recalled;
  true_positive += o.true_positive;
  false_positive += o.false_positive;
  merged += o.merged;
  recalled_by_merge += o.recalled_by_merge;
}

void ObstacleScore::add(const std::vector<TruthObject>& truth,
                        const std::vector<scene::SceneObject>& detections, const FrameMatch& match) {
  auto by_class = [this](scene::ObjectClass c) -> DetectionCounts* {
    return c == scene::ObjectClass::kWall ? &wall : c == scene::ObjectClass::kObstacle ? &obstacle : nullptr;
  };
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (!truth[t].care) continue;
    const scene::SceneObject& o = truth[t].object;
    const int d = match.truth_detection[t];
    DetectionCounts frame;
    frame.truth = 1;
    frame.recalled = d >= 0 ? 1 : 0;
    frame.recalled_by_merge = d >= 0 && match.truth_merged[t] ? 1 : 0;
    all.add(frame);
    if (DetectionCounts* c = by_class(o.object_class)) c->add(frame);
    const scene::SceneObject* det = d >= 0 ? &detections[static_cast<std::size_t>(d)] : nullptr;
    if (o.object_class == scene::ObjectClass::kWall && det) {
      ++wall_class.n;
      wall_class.k += det->object_class == scene::ObjectClass::kWall ? 1 : 0;
    }
    if (o.head_height) {
      ++head_height.n;
      head_height.k += det && det->head_height ? 1 : 0;
    }
    if (o.dynamic && det) {
      ++dynamic.n;
      dynamic.k += det->dynamic ? 1 : 0;
    }
  }
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (match.outcome[d] == DetectionOutcome::kDontCare) continue;
    DetectionCounts frame;
    const bool tp = match.outcome[d] == DetectionOutcome::kTruePositive;
    frame.true_positive = tp ? 1 : 0;
    frame.false_positive = tp ? 0 : 1;
    frame.merged = tp && match.detection_merged[d] ? 1 : 0;
    all.add(frame);
    if (DetectionCounts* c = by_class(detections[d].object_class)) c->add(frame);
  }
}

void IdentityTracker::add(const std::vector<TruthObject>& truth,
                          const std::vector<scene::SceneObject>& detections, const FrameMatch& match) {
  // The detections matched one-to-one: a cluster among them carries its own object's id; the
  // others it recalls are not tracked through it (their ids are not its to keep or to lose).
  std::vector<bool> one_to_one(detections.size(), false);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (match.truth_detection[t] >= 0 && !match.truth_merged[t])
      one_to_one[static_cast<std::size_t>(match.truth_detection[t])] = true;
  }
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const int d = match.truth_detection[t];
    if (!truth[t].care || d < 0) continue;
    if (match.truth_merged[t] && one_to_one[static_cast<std::size_t>(d)]) continue;
    ++tracked_;
    // Through a merged cluster: the truth objects it recalled, not the one a cluster matched
    // one-to-one holds (its id is still that object's to keep).
    const Last now{detections[static_cast<std::size_t>(d)].id, static_cast<bool>(match.truth_merged[t])};
    const auto it = last_.find(truth[t].object.id);
    if (it != last_.end() && it->second.detection_id != now.detection_id && !it->second.merged &&
        !now.merged) {
      ++switches_;
    }
    last_[truth[t].object.id] = now;
  }
}

void NegativeScore::add(const std::vector<TruthObject>& truth, const FrameMatch& match,
                        long long min_pixels) {
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const TruthObject& o = truth[t];
    const bool found = match.truth_detection[t] >= 0;
    if (o.voi_pixels >= min_pixels) {
      ++strict.n;
      strict.k += found ? 1 : 0;
    }
    if (!o.care) continue;
    ++counts.truth;
    counts.recalled += found ? 1 : 0;
    seen[o.object.id] = seen[o.object.id] || found;
    if (found && first_detection_m.count(o.object.id) == 0)
      first_detection_m[o.object.id] = o.object.distance_m;
  }
  for (DetectionOutcome outcome : match.outcome) {
    counts.true_positive += outcome == DetectionOutcome::kTruePositive ? 1 : 0;
    counts.false_positive += outcome == DetectionOutcome::kFalsePositive ? 1 : 0;
  }
}

MatchRule negative_match_rule() {
  MatchRule r;
  r.min_iou = 0.3;
  r.min_detection_inside = 0.5;
  r.merge_allowance = false;
  return r;
}

bool free_space_success(const std::optional<scene::FreeSpace>& ours,
                        const std::optional<scene::FreeSpace>& truth, double true_depth_along_ours_m) {
  if (!ours || !truth) return !ours && !truth;
  return true_depth_along_ours_m >= std::min(ours->depth_m, truth->depth_m) - 0.3 &&
         ours->depth_m >= 0.5 * truth->depth_m;
}

void FreeSpaceScore::add(const std::optional<scene::FreeSpace>& ours,
                         const std::optional<scene::FreeSpace>& truth, double true_depth_along_ours_m) {
  ++success.n;
  success.k += free_space_success(ours, truth, true_depth_along_ours_m) ? 1 : 0;
  if (ours && truth) {
    sum_abs_azimuth_error_deg += std::abs(ours->azimuth_deg - truth->azimuth_deg);
    ++azimuth_frames;
  }
}

scene::SceneFrame truth_as_detections(const scene::SceneFrame& truth,
                                      const std::map<int, LabelRegion>& regions) {
  scene::SceneFrame out = truth;
  out.objects.clear();
  for (const scene::SceneObject& o : truth.objects) {
    const auto it = regions.find(o.id);
    if (it == regions.end()) continue;
    out.objects.push_back(with_box(o, it->second.box));
  }
  return out;
}

long long default_min_pixels(int width, int height) {
  return std::llround(500.0 * static_cast<double>(width) * static_cast<double>(height) / (1280.0 * 720.0));
}

}  // namespace sov::eval

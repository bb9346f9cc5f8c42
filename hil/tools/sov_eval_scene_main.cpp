// sov-eval-scene: scores a scene log (and a labels dir) of a replay of a simulated recording against
// the recording's ground truth (gt/objects.jsonl, gt/labels, gt/depth, gt/poses.csv), inside the
// volume of interest: ground plane, obstacles, identity switches, negative obstacles, free space and
// the segmentation stage's time. One `key: value` line a figure.

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include "sov/common/cli.h"
#include "sov/eval/percentile.h"
#include "sov/eval/scene_metrics.h"
#include "sov/eval/trajectory_metrics.h"
#include "sov/recording/recording.h"
#include "sov/scene/scene_frame.h"
#include "sov/sim/ground_truth.h"
#include "sov/sim/simulator.h"

using namespace sov;

namespace {

namespace fs = std::filesystem;

constexpr double kMinNegativeDepthM = 0.20;  // the issue: ground falling away more than 20 cm
constexpr double kCorridorWidthM = 0.9;

int fail(const std::string& message) {
  std::cerr << "sov-eval-scene: " << message << "\n";
  return cli::kUsageExit;
}

/// One line of the scene log with the recording frame it belongs to.
struct LogFrame {
  scene::SceneFrame frame;
  std::size_t index = 0;  ///< recording frame
  int line = 0;
};

Result<std::vector<LogFrame>> read_scene_log(const fs::path& file, const recording::RecordingReader& rec) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": cannot open the scene log");
  std::unordered_map<TimestampNs, std::size_t> index_of;
  for (std::size_t i = 0; i < rec.frame_count(); ++i) index_of[rec.frame(i).t] = i;
  std::vector<LogFrame> out;
  std::vector<bool> seen(rec.frame_count(), false);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(line) + ": ";
    auto f = scene::parse_scene_frame(text);
    if (!f) return make_error(ErrorCode::kInvalidInput, where + f.error().message);
    const auto it = index_of.find(f->t);
    if (it == index_of.end()) {
      return make_error(ErrorCode::kInvalidInput, where + "frame t=" + std::to_string(f->t) +
                                                      " is not in the recording " + rec.dir().string());
    }
    if (seen[it->second]) {
      return make_error(ErrorCode::kInvalidInput,
                        where + "frame t=" + std::to_string(f->t) + " appears twice");
    }
    seen[it->second] = true;
    out.push_back(LogFrame{std::move(*f), it->second, line});
  }
  if (out.empty())
    return make_error(ErrorCode::kInvalidInput, file.string() + ": the scene log has no frame");
  return out;
}

/// gt/objects.jsonl, parsed, one frame per recording frame with the same timestamps.
Result<std::vector<scene::SceneFrame>> read_truth(const recording::RecordingReader& rec) {
  const fs::path file = rec.dir() / "gt" / "objects.jsonl";
  if (rec.gt_objects().size() != rec.frame_count()) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": needs one line a frame (" +
                                                    std::to_string(rec.gt_objects().size()) + " for " +
                                                    std::to_string(rec.frame_count()) + " frames)");
  }
  std::vector<scene::SceneFrame> out;
  for (std::size_t i = 0; i < rec.frame_count(); ++i) {
    const std::string where = file.string() + ":" + std::to_string(i + 1) + ": ";
    auto f = scene::parse_scene_frame(rec.gt_objects()[i]);
    if (!f) return make_error(ErrorCode::kInvalidInput, where + f.error().message);
    if (f->t != rec.frame(i).t)
      return make_error(ErrorCode::kInvalidInput, where + "not frame " + std::to_string(i));
    if (!f->ground) return make_error(ErrorCode::kInvalidInput, where + "no ground plane");
    out.push_back(std::move(*f));
  }
  return out;
}

/// What the figures of one frame need from the ground truth images.
struct FrameImages {
  cv::Mat voi;     ///< CV_8U, the pixels whose true 3-D point is in the VOI
  cv::Mat labels;  ///< CV_16U gt labels
  std::map<int, eval::LabelRegion> regions;
};

Result<FrameImages> load_truth_images(const recording::RecordingReader& rec, std::size_t i,
                                      const scene::SceneFrame& truth) {
  const std::string name = std::to_string(rec.frame(i).t) + ".png";
  auto depth_mm = rec.load_gt_depth(i);
  if (!depth_mm) return depth_mm.error();
  if (depth_mm->empty())
    return make_error(ErrorCode::kNotFound, (rec.dir() / "gt" / "depth" / name).string() + ": missing");
  auto labels = rec.load_gt_labels(i);
  if (!labels) return labels.error();
  if (labels->empty())
    return make_error(ErrorCode::kNotFound, (rec.dir() / "gt" / "labels" / name).string() + ": missing");
  cv::Mat depth_m;
  depth_mm->convertTo(depth_m, CV_32F, 1e-3);
  const recording::StereoCalibration& c = rec.calibration();
  FrameImages out;
  out.voi = eval::ground_voi_mask(depth_m, c.K0(0, 0), c.K0(0, 2), c.K0(1, 2), *truth.ground);
  out.labels = *labels;
  out.regions = eval::label_regions(out.labels, out.voi);
  return out;
}

Result<cv::Mat> load_our_labels(const fs::path& dir, TimestampNs t, cv::Size size) {
  const fs::path file = dir / (std::to_string(t) + ".png");
  if (!fs::exists(file)) return make_error(ErrorCode::kNotFound, file.string() + ": missing");
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) return make_error(ErrorCode::kInvalidInput, file.string() + ": not a readable PNG");
  if (m.type() != CV_16UC1 || m.size() != size) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": must be a uint16 one-channel image of " +
                                                    std::to_string(size.width) + "x" +
                                                    std::to_string(size.height));
  }
  return m;
}

/// Depth of the deepest pit of a scene object (m), 0 when it has none.
double pit_depth_m(const sim::SimObject& o) {
  double depth = 0;
  for (const sim::Primitive& p : o.parts) {
    if (p.kind == sim::PrimitiveKind::kPit) depth = std::max(depth, -p.lo.z());
  }
  return depth;
}

std::vector<scene::SceneObject> of_classes(const std::vector<scene::SceneObject>& objects,
                                           std::initializer_list<scene::ObjectClass> classes) {
  std::vector<scene::SceneObject> out;
  for (const scene::SceneObject& o : objects) {
    if (std::find(classes.begin(), classes.end(), o.object_class) != classes.end()) out.push_back(o);
  }
  return out;
}

const char* outcome_name(eval::DetectionOutcome o) {
  switch (o) {
    case eval::DetectionOutcome::kTruePositive: return "tp";
    case eval::DetectionOutcome::kFalsePositive: return "fp";
    case eval::DetectionOutcome::kDontCare: return "dont-care";
  }
  return "?";
}

void print_frame_matches(const char* kind, const std::vector<eval::TruthObject>& truth,
                         const std::vector<scene::SceneObject>& dets, const eval::FrameMatch& m) {
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const scene::SceneObject& o = truth[t].object;
    const int d = m.truth_detection[t];
    std::printf("  %s gt id %d %s px %lld box [%.0f %.0f %.0f %.0f]%s: ", kind, o.id,
                std::string(scene::to_string(o.object_class)).c_str(), truth[t].voi_pixels, o.bbox[0],
                o.bbox[1], o.bbox[2], o.bbox[3], truth[t].care ? "" : " (dont-care)");
    if (d < 0) {
      std::printf("missed\n");
      continue;
    }
    const scene::SceneObject& det = dets[static_cast<std::size_t>(d)];
    std::printf("det id %d iou %.3f%s\n", det.id, eval::box_iou(eval::box_of(det), eval::box_of(o)),
                m.truth_merged[t] ? " (merged cluster)" : "");
  }
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const scene::SceneObject& det = dets[d];
    std::printf("  %s det id %d %s box [%.0f %.0f %.0f %.0f]: %s%s\n", kind, det.id,
                std::string(scene::to_string(det.object_class)).c_str(), det.bbox[0], det.bbox[1],
                det.bbox[2], det.bbox[3], outcome_name(m.outcome[d]), m.detection_merged[d] ? " merged" : "");
  }
}

void print_stats(const char* key, std::vector<double> v, const char* unit_format) {
  if (v.empty()) {
    std::printf("%s: n/a (no frame)\n", key);
    return;
  }
  double sum = 0;
  for (double x : v) sum += x;
  const std::string f = std::string("%s: mean ") + unit_format + " p95 " + unit_format + " max " +
                        unit_format + " (over %zu frames)\n";
  std::printf(f.c_str(), key, sum / static_cast<double>(v.size()), eval::percentile(v, 95),
              *std::max_element(v.begin(), v.end()), v.size());
}

/// k / n with four decimals, "n/a" when n = 0 (nothing to score).
std::string ratio(long long k, long long n) {
  if (n == 0) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", static_cast<double>(k) / static_cast<double>(n));
  return buf;
}

void print_counts(const std::string& key, const eval::DetectionCounts& c) {
  std::printf("%s.precision: %s (tp %lld, fp %lld)\n", key.c_str(),
              ratio(c.true_positive, c.true_positive + c.false_positive).c_str(), c.true_positive,
              c.false_positive);
  std::printf("%s.recall: %s (recalled %lld of %lld, fn %lld)\n", key.c_str(),
              ratio(c.recalled, c.truth).c_str(), c.recalled, c.truth, c.truth - c.recalled);
}

/// --write-truth-log: the scene log a perfect segmentation would write (for checking the scorer).
int write_truth_log(const recording::RecordingReader& rec, const std::vector<scene::SceneFrame>& truth,
                    const fs::path& file) {
  std::ofstream out(file, std::ios::trunc);
  if (!out) return fail(file.string() + ": cannot write");
  for (std::size_t i = 0; i < rec.frame_count(); ++i) {
    auto images = load_truth_images(rec, i, truth[i]);
    if (!images) return fail(images.error().message);
    out << scene::to_json_line(eval::truth_as_detections(truth[i], images->regions)) << "\n";
  }
  out.close();
  if (!out) return fail(file.string() + ": write failed");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-eval-scene",
      "--recording REC --scene-log FILE [--labels-dir DIR] [--scenario S --seed N] [--per-frame] "
      "[--min-pixels N]",
      "Scores a scene log (FORMATS.md) of a replay of REC against REC's ground truth (gt/objects.jsonl,\n"
      "gt/labels, gt/depth; gt/poses.csv with --scenario), over the frames in the log, inside the\n"
      "simulator's volume of interest (VOI: heading frame at the foot point, 0-5 m forward, +-2.5 m\n"
      "sideways, -2..+2.2 m height). Ground: frames with a plane, angle and height error, ground pixel\n"
      "IoU (--labels-dir). Obstacles and walls: greedy one-to-one bbox IoU >= 0.5 against each GT\n"
      "object's box of its VOI pixels, plus the merged-cluster allowance; GT objects under --min-pixels\n"
      "VOI pixels are don't care. Walls' class, head-height recall, dynamic flags, identity switches.\n"
      "Negative obstacles: IoU >= 0.3 or half the detection inside. With --scenario/--seed (the sov-sim\n"
      "arguments of REC): pits shallower than 0.20 m are don't care, and the free direction is checked\n"
      "against the geometry. Prints one `key: value` line a figure; exit 2 on a bad input.\n"
      "--write-truth-log FILE writes the scene log a perfect segmentation would give, instead.");
  p.add_option("--recording", "REC", "simulated recording with gt/objects.jsonl, gt/labels and gt/depth");
  p.add_option("--scene-log", "FILE", "the replay's scene log (JSON Lines)");
  p.add_option("--labels-dir", "DIR", "the replay's labels (<t>.png, uint16, sov/scene/labels.h)");
  p.add_option("--scenario", "NAME", "sov-sim scenario of REC (pit depths, free-space truth)");
  p.add_option("--seed", "N", "sov-sim seed of REC");
  p.add_switch("--per-frame", "list every frame's matches");
  p.add_option("--min-pixels", "N",
               "GT objects with fewer VOI pixels are don't care (default 500 at 1280x720, "
               "scaled by the image area)");
  p.add_option("--write-truth-log", "FILE", "write the truth as a scene log (VOI boxes) and exit");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--recording")) return fail("--recording is required");
  auto seed_opt = p.int_value("--seed", 0, std::int64_t{1} << 62);
  if (!seed_opt) return fail(seed_opt.error().message);
  if (p.has("--scenario") != seed_opt->has_value()) return fail("--scenario and --seed go together");
  auto min_px_opt = p.int_value("--min-pixels", 1, 1'000'000'000);
  if (!min_px_opt) return fail(min_px_opt.error().message);

  auto rec = recording::RecordingReader::open(*p.value("--recording"));
  if (!rec) return fail(rec.error().message);
  auto truth = read_truth(*rec);
  if (!truth) return fail(truth.error().message);
  if (auto out = p.value("--write-truth-log")) return write_truth_log(*rec, *truth, *out);
  if (!p.value("--scene-log")) return fail("--scene-log is required");
  const fs::path log_file = *p.value("--scene-log");
  auto log = read_scene_log(log_file, *rec);
  if (!log) return fail(log.error().message);
  const std::optional<fs::path> labels_dir =
      p.value("--labels-dir") ? std::optional<fs::path>(*p.value("--labels-dir")) : std::nullopt;
  if (labels_dir && !fs::is_directory(*labels_dir)) return fail(labels_dir->string() + ": not a folder");
  const int width = rec->calibration().image_width, height = rec->calibration().image_height;
  const long long min_pixels = min_px_opt->value_or(eval::default_min_pixels(width, height));

  std::optional<sim::SimSetup> setup;
  if (seed_opt->has_value()) {
    auto su = sim::make_setup_for_recording(*p.value("--scenario"), static_cast<std::uint64_t>(**seed_opt),
                                            rec->frame_count(), width, height);
    if (!su) return fail(su.error().message);
    setup = std::move(*su);
    if (rec->gt_poses().size() != rec->frame_count())
      return fail((rec->dir() / "gt" / "poses.csv").string() + ": needs one pose a frame");
  }
  const std::vector<eval::TimedPose> gt_poses = eval::to_timed_poses(rec->gt_poses());

  std::vector<double> angle_err, height_err, iou_per_frame, stage_ms;
  long long with_plane = 0;
  eval::PixelIou ground_iou;
  eval::ObstacleScore obstacles;
  eval::IdentityTracker identity;
  eval::NegativeScore negatives;
  // Free space scored twice: with the negative obstacles of the issue (pits deeper than 0.2 m) as
  // blockers, and with every pit blocking, as gt/objects.jsonl's free_space is written.
  eval::FreeSpaceScore free_space, free_space_all_pits;
  const eval::MatchRule obstacle_rule;
  const eval::MatchRule negative_rule = eval::negative_match_rule();

  for (const LogFrame& lf : *log) {
    const scene::SceneFrame& ours = lf.frame;
    const scene::SceneFrame& gt = (*truth)[lf.index];
    auto images = load_truth_images(*rec, lf.index, gt);
    if (!images) return fail(images.error().message);

    if (ours.ground) {
      ++with_plane;
      const eval::PlaneError e = eval::plane_error(*ours.ground, *gt.ground);
      angle_err.push_back(e.angle_deg);
      height_err.push_back(e.height_m);
    }
    std::optional<eval::PixelIou> frame_iou;
    if (labels_dir) {
      auto our_labels = load_our_labels(*labels_dir, ours.t, images->labels.size());
      if (!our_labels) return fail(our_labels.error().message);
      frame_iou = eval::ground_pixel_iou(*our_labels, images->labels, images->voi);
      ground_iou.add(*frame_iou);
      if (frame_iou->union_pixels > 0) iou_per_frame.push_back(frame_iou->iou());
    }

    const auto truth_obstacles = eval::truth_objects(
        gt, images->regions, {scene::ObjectClass::kObstacle, scene::ObjectClass::kWall}, min_pixels);
    const auto dets = of_classes(ours.objects, {scene::ObjectClass::kObstacle, scene::ObjectClass::kWall});
    const eval::FrameMatch om = eval::match_detections(truth_obstacles, dets, obstacle_rule);
    obstacles.add(truth_obstacles, dets, om);
    identity.add(truth_obstacles, dets, om);

    auto truth_negatives =
        eval::truth_objects(gt, images->regions, {scene::ObjectClass::kNegative}, min_pixels);
    if (setup) {
      for (eval::TruthObject& t : truth_negatives) {
        const auto k = static_cast<std::size_t>(t.object.id - 1);
        if (k >= setup->scene.objects.size())
          return fail("gt object id " + std::to_string(t.object.id) +
                      " is not in the --scenario/--seed scene");
        if (pit_depth_m(setup->scene.objects[k]) < kMinNegativeDepthM) t.care = false;
      }
    }
    const auto neg_dets = of_classes(ours.objects, {scene::ObjectClass::kNegative});
    const eval::FrameMatch nm = eval::match_detections(truth_negatives, neg_dets, negative_rule);
    negatives.add(truth_negatives, nm, min_pixels);

    // The free direction's true depths along our azimuth and the true best directions: with the
    // issue's blockers (the headline free_space.success) and with every pit blocking.
    double true_depth = 0, true_depth_hazards = 0;
    std::optional<scene::FreeSpace> truth_hazards;
    if (setup) {
      const sim::SceneSnapshot snapshot = setup->scene.at(sim::sim_time_s(ours.t));
      const Eigen::Isometry3d& T_world_cam0 = gt_poses[lf.index].T_world_cam0;
      // The world rebuilt from --scenario/--seed must be REC's: the same head motion and free direction.
      const Eigen::Isometry3d T_sim = setup->trajectory.at(sim::sim_time_s(ours.t)).T_world_cam();
      const auto expect = sim::true_free_space(snapshot, T_world_cam0);
      if ((T_sim.translation() - T_world_cam0.translation()).norm() > 1e-3 ||
          expect.has_value() != gt.free_space.has_value() ||
          (expect && (std::abs(expect->depth_m - gt.free_space->depth_m) > 0.01 ||
                      std::abs(expect->azimuth_deg - gt.free_space->azimuth_deg) > 0.01))) {
        return fail(
            "--scenario/--seed do not reproduce REC's ground truth (gt/poses.csv, gt/objects.jsonl line " +
            std::to_string(lf.index + 1) + ")");
      }
      if (ours.free_space) {
        true_depth =
            sim::true_corridor_depth(snapshot, T_world_cam0, ours.free_space->azimuth_deg, kCorridorWidthM);
        true_depth_hazards = sim::true_corridor_depth(snapshot, T_world_cam0, ours.free_space->azimuth_deg,
                                                      kCorridorWidthM, {}, kMinNegativeDepthM);
      }
      sim::FreeSpaceOptions hazards;
      hazards.min_pit_depth_m = kMinNegativeDepthM;
      truth_hazards = sim::true_free_space(snapshot, T_world_cam0, {}, hazards);
      free_space.add(ours.free_space, truth_hazards, true_depth_hazards);
      free_space_all_pits.add(ours.free_space, gt.free_space, true_depth);
    }
    for (const auto& [stage, ms] : ours.stages_ms) {
      if (stage == "segmentation") stage_ms.push_back(ms);
    }

    if (p.has("--per-frame")) {
      std::printf("frame %lld t %lld (log line %d): ground %s", static_cast<long long>(lf.index),
                  static_cast<long long>(ours.t), lf.line, ours.ground ? "yes" : "none");
      if (ours.ground) {
        const eval::PlaneError e = eval::plane_error(*ours.ground, *gt.ground);
        std::printf(" angle %.3f deg height %.4f m", e.angle_deg, e.height_m);
      }
      if (frame_iou) std::printf(" ground iou %.4f", frame_iou->iou());
      if (setup) {
        // First as free_space.success scores it (pits deeper than 0.2 m block), then as
        // free_space.success_all_pits (every pit blocks, gt/objects.jsonl's free_space).
        std::printf(
            " free space %s",
            eval::free_space_success(ours.free_space, truth_hazards, true_depth_hazards) ? "ok" : "failed");
        if (ours.free_space)
          std::printf(" (ours %.1f deg %.2f m, true depth there %.2f m)", ours.free_space->azimuth_deg,
                      ours.free_space->depth_m, true_depth_hazards);
        if (truth_hazards)
          std::printf(" (gt %.1f deg %.2f m)", truth_hazards->azimuth_deg, truth_hazards->depth_m);
        std::printf(" all pits %s",
                    eval::free_space_success(ours.free_space, gt.free_space, true_depth) ? "ok" : "failed");
        if (ours.free_space) std::printf(" (true depth there %.2f m)", true_depth);
        if (gt.free_space)
          std::printf(" (gt %.1f deg %.2f m)", gt.free_space->azimuth_deg, gt.free_space->depth_m);
      }
      std::printf("\n");
      print_frame_matches("obstacle", truth_obstacles, dets, om);
      print_frame_matches("negative", truth_negatives, neg_dets, nm);
    }
  }

  const std::size_t n = log->size();
  std::printf("recording: %s (%dx%d, %zu frames)\n", rec->dir().string().c_str(), width, height,
              rec->frame_count());
  std::printf("scene_log: %s (%zu frames scored)\n", log_file.string().c_str(), n);
  std::printf("min_pixels: %lld (GT objects with fewer pixels in the VOI are don't care)\n", min_pixels);
  std::printf("ground.frames_with_plane: %.2f %% (%lld of %zu; issue >= 99 %%)\n",
              100.0 * static_cast<double>(with_plane) / static_cast<double>(n), with_plane, n);
  print_stats("ground.angle_error_deg", angle_err, "%.3f");
  print_stats("ground.height_error_m", height_err, "%.4f");
  if (labels_dir) {
    std::printf("ground.pixel_iou: %.4f (VOI pixels summed over %zu frames: %lld of %lld)\n",
                ground_iou.iou(), n, ground_iou.intersection, ground_iou.union_pixels);
    double sum = 0;
    for (double x : iou_per_frame) sum += x;
    std::printf("ground.pixel_iou_frame_mean: %.4f (over %zu frames with ground pixels)\n",
                iou_per_frame.empty() ? 1.0 : sum / static_cast<double>(iou_per_frame.size()),
                iou_per_frame.size());
  } else {
    std::printf("ground.pixel_iou: n/a (needs --labels-dir)\n");
  }

  print_counts("obstacles", obstacles.all);
  std::printf("obstacles.merged: %lld clusters (recalling %lld GT objects that had no one-to-one match)\n",
              obstacles.all.merged, obstacles.all.recalled_by_merge);
  print_counts("obstacles.obstacle", obstacles.obstacle);
  print_counts("obstacles.wall", obstacles.wall);
  std::printf("obstacles.wall_class: %s (%lld of %lld matched GT walls detected as walls; issue >= 0.9)\n",
              ratio(obstacles.wall_class.k, obstacles.wall_class.n).c_str(), obstacles.wall_class.k,
              obstacles.wall_class.n);
  std::printf("obstacles.head_height_recall: %s (%lld of %lld GT head-height objects; issue >= 0.95)\n",
              ratio(obstacles.head_height.k, obstacles.head_height.n).c_str(), obstacles.head_height.k,
              obstacles.head_height.n);
  std::printf("obstacles.dynamic: %s (%lld of %lld matched GT dynamic objects detected as dynamic)\n",
              ratio(obstacles.dynamic.k, obstacles.dynamic.n).c_str(), obstacles.dynamic.k,
              obstacles.dynamic.n);
  std::printf("identity.switches: %lld\n", identity.switches());
  std::printf("identity.tracked_object_frames: %lld\n", identity.tracked_object_frames());
  std::printf("identity.switches_per_100: %.3f (issue <= 1)\n", identity.switches_per_100());

  std::printf(
      "negatives.match: bbox IoU >= 0.3 or >= 0.5 of the detection inside the GT box (a hole's visible "
      "extent is ill-defined)\n");
  std::printf("negatives.depth_rule: %s\n", setup ? "pits shallower than 0.20 m are don't care"
                                                  : "every GT negative counts (no --scenario/--seed)");
  print_counts("negatives", negatives.counts);
  std::printf("negatives.strict_recall: %s (%lld of %lld, shallow pits included)\n",
              ratio(negatives.strict.k, negatives.strict.n).c_str(), negatives.strict.k, negatives.strict.n);
  if (negatives.first_detection_m.empty()) {
    std::printf("negatives.detection_distance_m: n/a (0 of %zu GT negatives detected)\n",
                negatives.seen.size());
  } else {
    double lo = 1e9, hi = 0;
    for (const auto& [id, m] : negatives.first_detection_m) lo = std::min(lo, m), hi = std::max(hi, m);
    std::printf(
        "negatives.detection_distance_m: max %.2f min %.2f (first detection; %zu of %zu GT negatives)\n", hi,
        lo, negatives.first_detection_m.size(), negatives.seen.size());
  }
  if (setup) {
    std::printf("free_space.blockers: standing and hanging obstacles, pits deeper than %.2f m\n",
                kMinNegativeDepthM);
    std::printf("free_space.success: %.2f %% (%lld of %lld frames; issue >= 95 %%)\n",
                100.0 * free_space.success.value(), free_space.success.k, free_space.success.n);
    std::printf(
        "free_space.success_all_pits: %.2f %% (%lld of %lld frames; every pit blocks, as gt/objects.jsonl)\n",
        100.0 * free_space_all_pits.success.value(), free_space_all_pits.success.k,
        free_space_all_pits.success.n);
    std::printf("free_space.azimuth_error_deg: mean %.2f (over %lld frames with both directions)\n",
                free_space.mean_abs_azimuth_error_deg(), free_space.azimuth_frames);
  } else {
    std::printf("free_space.success: n/a (needs --scenario/--seed)\n");
  }
  if (stage_ms.empty()) {
    std::printf("stage_ms.segmentation: n/a (not in stages_ms)\n");
  } else {
    std::printf("stage_ms.segmentation: median %.2f p95 %.2f (over %zu frames)\n",
                eval::percentile(stage_ms, 50), eval::percentile(stage_ms, 95), stage_ms.size());
  }
  return 0;
}

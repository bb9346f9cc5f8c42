// sov-eval-footprint: runs the Pipeline over a recording with gt/disparity (KITTI) and scores the
// bird's-eye footprints of the obstacles it labels against the obstacles of the ground-truth
// disparity: points 0.15..2.2 m above a plane fit to the ground-truth points, on a grid in that
// plane's heading frame.

#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sov/common/cli.h"
#include "sov/common/health.h"
#include "sov/eval/disparity_metrics.h"
#include "sov/eval/footprint_metrics.h"
#include "sov/pipeline/pipeline.h"
#include "sov/recording/recording.h"

using namespace sov;

namespace {

constexpr double kObstacleAboveM = 0.15;  // GT obstacle points: higher than this above the plane ...
constexpr double kObstacleUpToM = 2.2;    // ... and at most this (the VOI's top)
constexpr long long kMaxGridCells = 4'000'000;

int fail(const std::string& message) {
  std::cerr << "sov-eval-footprint: " << message << "\n";
  return cli::kUsageExit;
}

void print_ratio(const std::string& key, const std::optional<double>& r) {
  if (r) {
    std::printf("%s: %.4f\n", key.c_str(), *r);
  } else {
    std::printf("%s: n/a\n", key.c_str());
  }
}

/// The agreement of one variant of our points ("our_" restricted to gt pixels, "all_our_" not).
struct Variant {
  long long points = 0;
  eval::FootprintScore score;
  void add(const Variant& o) {
    points += o.points;
    score.add(o.score);
  }
  void print(const std::string& prefix, const std::string& tag) const {
    std::printf("%s%sour_points: %lld\n", prefix.c_str(), tag.c_str(), points);
    std::printf("%s%sour_cells: %lld\n", prefix.c_str(), tag.c_str(), score.our_cells);
    print_ratio(prefix + tag + "precision", score.precision());
    print_ratio(prefix + tag + "recall", score.recall());
    print_ratio(prefix + tag + "precision_tol1", score.precision_tol());
    print_ratio(prefix + tag + "recall_tol1", score.recall_tol());
  }
};

struct FrameFigures {
  long long gt_points = 0, gt_obstacle_points = 0, gt_cells = 0;
  Variant on_gt;  ///< our object pixels where gt/disparity exists too
  Variant all;    ///< every object pixel with our disparity
  void add(const FrameFigures& o) {
    gt_points += o.gt_points;
    gt_obstacle_points += o.gt_obstacle_points;
    gt_cells += o.gt_cells;
    on_gt.add(o.on_gt);
    all.add(o.all);
  }
  void print(const std::string& prefix) const {
    std::printf("%sgt_points: %lld\n", prefix.c_str(), gt_points);
    std::printf("%sgt_obstacle_points: %lld\n", prefix.c_str(), gt_obstacle_points);
    std::printf("%sgt_cells: %lld\n", prefix.c_str(), gt_cells);
    on_gt.print(prefix, "");
    all.print(prefix, "all_");
  }
};

Variant score_variant(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g, const cv::Mat& mask,
                      const eval::GroundFrame& ground, const eval::FootprintGrid& grid, int min_points,
                      const cv::Mat& gt_occupied) {
  Variant v;
  const auto points = eval::points_from_disparity(disparity, g.f_px, g.cx, g.cy, g.baseline_m, mask);
  const cv::Mat counts = eval::count_footprints(points, ground, grid);
  v.points = static_cast<long long>(cv::sum(counts)[0]);
  v.score = eval::score_footprints(eval::occupied_cells(counts, min_points), gt_occupied);
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-eval-footprint",
      "--recording REC [--voi-forward M] [--voi-half-width M] [--cell M] [--min-points N] [--per-frame]",
      "Runs the Pipeline (default PipelineConfig, the fusion's and segmentation's volume of interest\n"
      "set to --voi-forward and --voi-half-width) on every frame of REC and, on the frames with\n"
      "gt/disparity, compares bird's-eye occupancy on a grid of --cell metres in the heading frame of\n"
      "the ground-truth ground plane (forward 0..M along the optical axis projected on the plane,\n"
      "|lateral| <= half width). The plane is a RANSAC fit (3 points, 0.05 m, normal within 30 deg of\n"
      "-y, then least squares on its inliers) to the 3-D points of gt/disparity (calibration's\n"
      "rectified geometry). Ground-truth obstacles are its points 0.15..2.2 m above the plane; ours are\n"
      "the pixels the segmentation labels with an object id, placed with our disparity. A cell is\n"
      "occupied with at least --min-points points. Prints precision (our occupied cells the ground\n"
      "truth occupies) and recall (ground-truth cells we occupy), also with a one-cell tolerance\n"
      "(_tol1: matched when the other side occupies the cell or one of its 8 neighbours), as `key:\n"
      "value` lines: totals over the frames, and per frame with --per-frame. The ground truth (LiDAR\n"
      "on KITTI) is sparse: `our_*` count only our pixels where gt/disparity exists too, `all_our_*`\n"
      "every labelled pixel. A ratio without cells to divide by prints n/a. Exit 2 on a bad input.");
  p.add_option("--recording", "REC", "recording folder with gt/disparity");
  p.add_option("--voi-forward", "M", "volume of interest ahead, metres (default 20)");
  p.add_option("--voi-half-width", "M", "volume of interest to each side, metres (default 5)");
  p.add_option("--cell", "M", "bird's-eye cell size, metres (default 0.2)");
  p.add_option("--min-points", "N", "points that make a cell occupied (default 3)");
  p.add_switch("--per-frame", "also print the figures of every frame (keys frame.<index>.*)");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--recording")) return fail("--recording is required");
  auto forward_opt = p.double_value("--voi-forward", 0.5, 200.0);
  if (!forward_opt) return fail(forward_opt.error().message);
  auto half_width_opt = p.double_value("--voi-half-width", 0.5, 100.0);
  if (!half_width_opt) return fail(half_width_opt.error().message);
  auto cell_opt = p.double_value("--cell", 0.01, 5.0);
  if (!cell_opt) return fail(cell_opt.error().message);
  auto min_points_opt = p.int_value("--min-points", 1, 1'000'000);
  if (!min_points_opt) return fail(min_points_opt.error().message);
  eval::FootprintGrid grid;
  grid.forward_m = forward_opt->value_or(20.0);
  grid.half_width_m = half_width_opt->value_or(5.0);
  grid.cell_m = cell_opt->value_or(0.2);
  const int min_points = static_cast<int>(min_points_opt->value_or(3));
  if (static_cast<long long>(grid.rows()) * grid.cols() > kMaxGridCells)
    return fail("the grid would have more than " + std::to_string(kMaxGridCells) +
                " cells: use a larger --cell");

  auto rec = recording::RecordingReader::open(*p.value("--recording"));
  if (!rec) return fail(rec.error().message);

  pipeline::PipelineConfig config;
  pipeline::set_volume_of_interest(config, static_cast<float>(grid.forward_m),
                                   static_cast<float>(grid.half_width_m));
  pipeline::Pipeline pipe(rec->calibration(), config);
  // The geometry of the rectified left image gt/disparity lives in: the pipeline's own.
  const pipeline::RectifiedGeometry gt_geometry = pipeline::RectifyStage(rec->calibration(), 1e9).geometry();
  const eval::HeightBand obstacle_band{kObstacleAboveM, kObstacleUpToM};

  std::printf("recording: %s\n", p.value("--recording")->c_str());
  std::printf("voi_forward_m: %.2f\nvoi_half_width_m: %.2f\ncell_m: %.3f\nmin_points: %d\n", grid.forward_m,
              grid.half_width_m, grid.cell_m, min_points);
  std::printf(
      "note: the ground truth (gt/disparity) is sparse; our_* count our object pixels only where it "
      "exists too, all_our_* every object pixel\n");

  FrameFigures total;
  std::size_t frames_without_gt = 0, frames_without_plane = 0, frames_scored = 0, objects = 0;
  recording::ImuSlicer imu(rec->imu());
  TimestampNs previous_t = std::numeric_limits<TimestampNs>::min();
  for (std::size_t i = 0; i < rec->frame_count(); ++i) {
    auto images = rec->load_frame(i);
    if (!images) return fail(images.error().message);
    pipeline::StereoFrame frame{
        images->t, static_cast<std::int64_t>(i), std::move(images->left), std::move(images->right), {}};
    // The IMU samples of (previous frame, this frame], as replay hands them to the pipeline.
    frame.imu = imu.next(previous_t, frame.t);
    previous_t = frame.t;
    const pipeline::PipelineOutput out = pipe.process(frame);

    auto gt_u16 = rec->load_gt_disparity(i);
    if (!gt_u16) return fail(gt_u16.error().message);
    if (gt_u16->empty()) {
      ++frames_without_gt;
      continue;
    }
    if (gt_u16->size() != gt_geometry.size) {
      return fail("frame " + std::to_string(i) + ": gt/disparity is not of the image size");
    }
    const cv::Mat gt_disparity = eval::decode_disparity_u16(*gt_u16);
    const auto gt_points = eval::points_from_disparity(gt_disparity, gt_geometry.f_px, gt_geometry.cx,
                                                       gt_geometry.cy, gt_geometry.baseline_m);
    const auto plane = eval::fit_ground_plane(gt_points);
    const std::string prefix = "frame." + std::to_string(i) + ".";
    if (!plane) {
      ++frames_without_plane;
      if (p.has("--per-frame")) std::printf("%sgt_plane: none\n", prefix.c_str());
      continue;
    }
    ++frames_scored;
    objects += out.scene.objects.size();

    FrameFigures fig;
    fig.gt_points = static_cast<long long>(gt_points.size());
    const cv::Mat gt_counts = eval::count_footprints(gt_points, plane->ground, grid, obstacle_band);
    const cv::Mat gt_occupied = eval::occupied_cells(gt_counts, min_points);
    fig.gt_obstacle_points = static_cast<long long>(cv::sum(gt_counts)[0]);
    fig.gt_cells = cv::countNonZero(gt_occupied);
    const cv::Mat& disparity = out.disparity.disparity;
    if (!out.labels.empty() && !disparity.empty()) {
      if (out.labels.size() != gt_u16->size() || disparity.size() != gt_u16->size() ||
          out.labels.type() != CV_16UC1) {
        return fail("frame " + std::to_string(i) +
                    ": the pipeline's labels or disparity are not of the input size");
      }
      const cv::Mat objects_mask = eval::object_label_mask(out.labels);
      const cv::Mat on_gt_mask = objects_mask & (gt_disparity > 0);
      const pipeline::RectifiedGeometry& g = out.disparity.geometry;
      fig.on_gt = score_variant(disparity, g, on_gt_mask, plane->ground, grid, min_points, gt_occupied);
      fig.all = score_variant(disparity, g, objects_mask, plane->ground, grid, min_points, gt_occupied);
    } else {
      fig.on_gt.score = fig.all.score =
          eval::score_footprints(cv::Mat::zeros(gt_occupied.size(), CV_8UC1), gt_occupied);
    }
    total.add(fig);

    if (p.has("--per-frame")) {
      std::printf("%st: %lld\n", prefix.c_str(), static_cast<long long>(frame.t));
      std::printf("%shealth: %s\n", prefix.c_str(), std::string(to_string(out.scene.health)).c_str());
      std::printf("%sobjects: %zu\n", prefix.c_str(), out.scene.objects.size());
      std::printf("%sgt_plane_height_m: %.3f\n", prefix.c_str(), plane->ground.d);
      std::printf("%sgt_plane_tilt_deg: %.2f\n", prefix.c_str(), plane->ground.tilt_deg());
      std::printf("%sgt_plane_inliers: %zu\n", prefix.c_str(), plane->inliers);
      if (out.scene.ground) {
        std::printf("%sour_plane_height_m: %.3f\n", prefix.c_str(), out.scene.ground->camera_height_m);
      } else {
        std::printf("%sour_plane_height_m: n/a\n", prefix.c_str());
      }
      fig.print(prefix);
    }
  }
  if (frames_without_gt == rec->frame_count())
    return fail(*p.value("--recording") + ": no frame has gt/disparity");

  std::printf("frames: %zu\nframes_scored: %zu\nframes_without_gt: %zu\nframes_without_plane: %zu\n",
              rec->frame_count(), frames_scored, frames_without_gt, frames_without_plane);
  std::printf("objects: %zu\n", objects);
  total.print("");
  return 0;
}

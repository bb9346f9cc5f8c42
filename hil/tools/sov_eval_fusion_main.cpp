// sov-eval-fusion: runs rectify + disparity + egomotion (or the ground-truth motion) + the dynamics
// and fusion stages over a simulated recording and scores the fused depth against the
// single-frame depth, and the dynamic masks against the simulator's per-pixel object ids.
// With --baseline a second model with the previous configuration (full-resolution model) runs on
// the same frames, so both are timed side by side in one run.

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "sov/common/cli.h"
#include "sov/egomotion/egomotion_stage.h"
#include "sov/eval/fusion_metrics.h"
#include "sov/eval/percentile.h"
#include "sov/fusion/fusion_stages.h"
#include "sov/pipeline/disparity_stage.h"
#include "sov/pipeline/rectify_stage.h"
#include "sov/recording/recording.h"
#include "sov/sim/renderer.h"
#include "sov/sim/simulator.h"

using namespace sov;

namespace {

Eigen::Isometry3d to_isometry(const recording::PoseSample& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond(s.q_wxyz[0], s.q_wxyz[1], s.q_wxyz[2], s.q_wxyz[3]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(s.p[0], s.p[1], s.p[2]);
  return T;
}

/// CPU time of the calling thread, ms: the stages are single-threaded, and on a shared machine the
/// wall clock also counts the time other processes had the core.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

using eval::percentile;

/// Where the fused error is: per class of pixel (0 smooth static, 1 depth edge, 2 dynamic), the
/// covered pixels, the fused and the single-frame relative error summed over them, the signed fused
/// error, and the part of the fused error from outliers (> 10 %).
struct Breakdown {
  double n[3] = {0, 0, 0}, fused[3] = {0, 0, 0}, single[3] = {0, 0, 0}, signed_fused[3] = {0, 0, 0},
         outlier[3] = {0, 0, 0}, outlier_n[3] = {0, 0, 0}, signed_single[3] = {0, 0, 0};
  double voi_px[2] = {0, 0}, voi_covered[2] = {0, 0};  ///< static / dynamic gt pixels in the VOI
  double bin_n[5] = {}, bin_single[5] = {}, bin_fused[5] = {}, bin_abs_single[5] = {}, bin_abs_fused[5] = {};
  void add(const cv::Mat& gt, const cv::Mat& fused_z, const cv::Mat& single_z, const cv::Mat& voi,
           const cv::Mat& dyn) {
    cv::Mat lo, hi;
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
    cv::erode(gt, lo, k);
    cv::dilate(gt, hi, k);
    for (int v = 0; v < gt.rows; ++v) {
      for (int u = 0; u < gt.cols; ++u) {
        const float g = gt.at<float>(v, u), f = fused_z.at<float>(v, u), sz = single_z.at<float>(v, u);
        if (voi.at<std::uint8_t>(v, u) == 0 || !(g > 0)) continue;
        const int moving = (!dyn.empty() && dyn.at<std::uint8_t>(v, u) != 0) ? 1 : 0;
        voi_px[moving] += 1;
        voi_covered[moving] += f > 0 ? 1 : 0;
        if (!(f > 0)) continue;
        const int c = (!dyn.empty() && dyn.at<std::uint8_t>(v, u) != 0)       ? 2
                      : (hi.at<float>(v, u) - lo.at<float>(v, u) > 0.05f * g) ? 1
                                                                              : 0;
        const double e = std::abs(f - g) / g;
        n[c] += 1;
        fused[c] += e;
        signed_fused[c] += (f - g) / g;
        single[c] += sz > 0 ? std::abs(sz - g) / g : 0;
        signed_single[c] += sz > 0 ? (sz - g) / g : 0;
        if (c == 0 && sz > 0) {
          const int b = std::min(4, static_cast<int>(g));
          bin_n[b] += 1;
          bin_single[b] += (sz - g) / g;
          bin_fused[b] += (f - g) / g;
          bin_abs_single[b] += std::abs(sz - g) / g;
          bin_abs_fused[b] += std::abs(f - g) / g;
        }
        if (e > 0.1) {
          outlier[c] += e;
          outlier_n[c] += 1;
        }
      }
    }
  }
  void print(const std::string& name) const {
    for (int b = 0; b < 5; ++b) {
      if (bin_n[b] == 0) continue;
      std::printf(
          "[%s] smooth static at %d-%d m: %5.1f %% of them; single-frame %.2f %% (signed %+.2f %%), fused "
          "%.2f %% "
          "(signed %+.2f %%)\n",
          name.c_str(), b, b + 1, 100 * bin_n[b] / n[0], 100 * bin_abs_single[b] / bin_n[b],
          100 * bin_single[b] / bin_n[b], 100 * bin_abs_fused[b] / bin_n[b], 100 * bin_fused[b] / bin_n[b]);
    }
    std::printf(
        "[%s] coverage of the VOI's static pixels %.1f %%, of its dynamic-object pixels %.1f %% (%.1f %% of "
        "the VOI's pixels are dynamic)\n",
        name.c_str(), voi_px[0] > 0 ? 100 * voi_covered[0] / voi_px[0] : 0.0,
        voi_px[1] > 0 ? 100 * voi_covered[1] / voi_px[1] : 0.0,
        100 * voi_px[1] / std::max(1.0, voi_px[0] + voi_px[1]));
    const char* names[3] = {"smooth static", "depth edge", "dynamic"};
    double total = n[0] + n[1] + n[2];
    for (int c = 0; c < 3; ++c) {
      if (n[c] == 0) continue;
      std::printf(
          "[%s] %-13s %5.1f %% of covered px: fused %.2f %% (signed %+.2f %%, outliers >10%% %.2f %% of px "
          "giving %.2f %% points), single-frame on them %.2f %% (signed %+.2f %%)\n",
          name.c_str(), names[c], 100 * n[c] / total, 100 * fused[c] / n[c], 100 * signed_fused[c] / n[c],
          100 * outlier_n[c] / n[c], 100 * outlier[c] / n[c], 100 * single[c] / n[c],
          100 * signed_single[c] / n[c]);
    }
  }
};

/// One fusion configuration under test, with its own stages and scores.
struct Variant {
  Variant(std::string n, const fusion::FusionConfig& c)
      : name(std::move(n)), config(c), stages(fusion::make_fusion_stages(c, 1e9, 1e9)) {}
  std::string name;
  fusion::FusionConfig config;
  fusion::FusionStages stages;
  eval::DepthDeviation fused;
  eval::DynamicScore dynamics;
  Breakdown breakdown;
  std::size_t max_model = 0;
  std::vector<double> cpu_ms[2];
};

/// The configuration before the half-resolution model (issue 3): a point per pixel, superpixels
/// on the image at 320 px wide.
fusion::FusionConfig baseline_config() {
  fusion::FusionConfig c;
  c.model_downscale = 1;
  c.superpixel_max_width = 320;
  return c;
}

int fail(const std::string& message) {
  std::cerr << "sov-eval-fusion: " << message << "\n";
  return cli::kUsageExit;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-eval-fusion",
      "--recording REC [--frames N] [--motion vo|gt] [--baseline] [--scenario NAME --seed N]",
      "Runs RectifyStage and DisparityStage (default DisparityConfig), the egomotion stage with REC's\n"
      "IMU samples (--motion vo, the default, as the pipeline does; a failed estimate is an untrusted\n"
      "identity) or the ground-truth motion of REC/gt/poses.csv (--motion gt), then the dynamics and\n"
      "fusion stages (default FusionConfig). Prints the mean\n"
      "relative deviation |z - z_gt| / z_gt of the single-frame depth f*b/d and of the fused depth, and\n"
      "their coverage, over the ground-truth pixels inside the fusion's volume of interest (camera\n"
      "frame), from the frame where points can first be confident on. With --scenario and --seed (the\n"
      "sov-sim arguments that made REC) it re-renders the object ids and prints the dynamic recall on\n"
      "the dynamic objects' pixels and the false-positive rate on static pixels, inside the VOI, from\n"
      "the second frame on. Then the stages' median and p95 time (wall, and CPU time of the thread).\n"
      "--baseline also runs the previous configuration (full-resolution model, superpixels at 320 px)\n"
      "on the same frames and motion and prints its scores and times too. Exit 2 on a bad input.");
  p.add_option("--recording", "REC", "recording folder with gt/poses.csv and gt/depth");
  p.add_option("--frames", "N", "process at most N frames (default: all)");
  p.add_option("--motion", "SOURCE", "vo: the egomotion stage (default); gt: the recording's true poses");
  p.add_switch("--baseline", "also run the previous configuration side by side");
  p.add_option("--refine-window", "N", "DisparityConfig::refine_window (default: the config's; 0 = off)");
  p.add_switch("--full-res-disparity", "DisparityConfig::half_resolution = false (slow; for comparison)");
  p.add_switch("--breakdown",
               "print where the fused error is: smooth, depth-edge and dynamic pixels, outliers");
  p.add_option("--scenario", "NAME", "sov-sim scenario of REC, for the dynamic-object truth");
  p.add_option("--seed", "N", "sov-sim seed of REC");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--recording")) return fail("--recording is required");
  const std::string motion_source = p.value("--motion").value_or("vo");
  if (motion_source != "vo" && motion_source != "gt")
    return fail("--motion must be 'vo' or 'gt', not '" + motion_source + "'");
  const bool use_gt_motion = motion_source == "gt";
  auto frames_opt = p.int_value("--frames", 1, 1000000);
  if (!frames_opt) return fail(frames_opt.error().message);
  auto seed_opt = p.int_value("--seed", 0, std::int64_t{1} << 62);
  if (!seed_opt) return fail(seed_opt.error().message);
  if (p.has("--scenario") != seed_opt->has_value()) return fail("--scenario and --seed go together");

  auto rec = recording::RecordingReader::open(*p.value("--recording"));
  if (!rec) return fail(rec.error().message);
  const std::size_t n = std::min<std::size_t>(rec->frame_count(), frames_opt->value_or(1000000));
  if (rec->gt_poses().size() < n) return fail("the recording has fewer gt poses than frames (gt/poses.csv)");

  std::optional<sim::SimSetup> setup;
  if (seed_opt->has_value()) {
    auto su = sim::make_setup_for_recording(*p.value("--scenario"), static_cast<std::uint64_t>(**seed_opt),
                                            rec->frame_count(), rec->calibration().image_width,
                                            rec->calibration().image_height);
    if (!su) return fail(su.error().message);
    setup = std::move(*su);
  }

  pipeline::RectifyStage rectify(rec->calibration(), 1e9);
  pipeline::DisparityConfig disparity_config;
  auto refine_opt = p.int_value("--refine-window", 0, 31);
  if (!refine_opt) return fail(refine_opt.error().message);
  if (refine_opt->has_value()) disparity_config.refine_window = static_cast<int>(**refine_opt);
  if (p.has("--full-res-disparity")) disparity_config.half_resolution = false;
  pipeline::DisparityStage disparity(disparity_config, 1e9);
  egomotion::EgomotionStage egomotion(egomotion::EgomotionConfig{}, rec->calibration().T_imu_cam0, 1e9);
  std::vector<Variant> variants;
  variants.push_back(Variant("current", fusion::FusionConfig{}));
  if (p.has("--baseline")) variants.push_back(Variant("baseline", baseline_config()));
  const fusion::FusionConfig& config = variants.front().config;
  pipeline::StageRunner runner;
  const eval::CameraBox box{-config.voi.left_m, config.voi.right_m, -config.voi.up_m,
                            config.voi.down_m,  -config.voi.back_m, config.voi.front_m};
  const std::size_t first_scored = config.min_confidence - 1u;
  eval::DepthDeviation single_total;
  std::size_t motion_failures = 0;

  recording::ImuSlicer imu(rec->imu());
  TimestampNs previous_t = std::numeric_limits<TimestampNs>::min();
  Eigen::Isometry3d T_world_prev = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    auto images = rec->load_frame(i);
    if (!images) return fail(images.error().message);
    pipeline::StereoFrame sf;
    sf.t = images->t;
    sf.index = static_cast<std::int64_t>(i);
    sf.left = images->left;
    sf.right = images->right;
    // The IMU samples of (previous frame, this frame], as replay hands them to the pipeline.
    sf.imu = imu.next(previous_t, sf.t);
    previous_t = sf.t;
    pipeline::FrameTimings timings;
    auto rect = runner.run(rectify, sf, timings);
    if (!rect) return fail(rect.error().message);
    auto disp = runner.run(disparity, *rect, timings);
    if (!disp) return fail(disp.error().message);

    const Eigen::Isometry3d T_world_curr = to_isometry(rec->gt_poses()[i]);
    pipeline::MotionEstimate motion;
    motion.t = sf.t;
    motion.index = sf.index;
    if (use_gt_motion) {
      if (i > 0) {
        motion.T_curr_prev = T_world_curr.inverse() * T_world_prev;
        motion.confidence = 1;
        motion.source = pipeline::MotionSource::kVision;
      }
    } else {
      auto m = runner.run(egomotion, egomotion::EgomotionInput{&*rect, &sf.imu}, timings);
      // As the pipeline: a failed estimate is an identity nobody may trust (the model restarts).
      if (m) {
        motion = *m;
      } else {
        ++motion_failures;
      }
    }
    T_world_prev = T_world_curr;

    auto gt_mm = rec->load_gt_depth(i);
    if (!gt_mm) return fail(gt_mm.error().message);
    if (gt_mm->empty()) return fail("frame " + std::to_string(i) + " has no gt/depth");
    cv::Mat gt;
    gt_mm->convertTo(gt, CV_32F, 1e-3);
    const pipeline::RectifiedGeometry& g = rect->geometry;
    const cv::Mat voi = eval::box_mask(gt, g.f_px, g.cx, g.cy, box);
    const auto single =
        eval::depth_deviation(gt, eval::depth_from_disparity(disp->disparity, g.f_px, g.baseline_m), voi);
    cv::Mat truth;
    if (setup && i > 0) {
      sim::RenderOptions ro;
      const sim::View view = sim::render_view(setup->scene, setup->scene.at(sim::sim_time_s(sf.t)),
                                              setup->camera, T_world_curr, ro);
      // The re-rendered depth must be the recording's: else --scenario/--seed are not REC's.
      cv::Mat diff;
      cv::absdiff(view.depth, gt, diff);
      if (static_cast<std::size_t>(cv::countNonZero(diff > 0.002f)) > gt.total() / 100) {
        return fail("--scenario/--seed do not reproduce REC's ground-truth depth");
      }
      truth = cv::Mat::zeros(gt.size(), CV_8UC1);
      for (int v = 0; v < gt.rows; ++v) {
        for (int u = 0; u < gt.cols; ++u) {
          const int id = view.ids.at<int>(v, u);
          if (id > 0 && setup->scene.objects[static_cast<std::size_t>(id - 1)].dynamic())
            truth.at<std::uint8_t>(v, u) = 255;
        }
      }
    }
    if (i >= first_scored) single_total.add(single);
    std::printf("frame %3zu  single %.2f %% cov %.1f %%", i, 100 * single.mean(), 100 * single.coverage());
    for (Variant& var : variants) {
      const fusion::FusionInput in{&*rect, &*disp, &motion};
      const double c0 = thread_cpu_ms();
      auto dyn = runner.run(*var.stages.dynamics, in, timings);
      const double c1 = thread_cpu_ms();
      if (!dyn) return fail(dyn.error().message);
      auto fused = runner.run(*var.stages.fusion, fusion::FusionStageInput{in, &*dyn}, timings);
      const double c2 = thread_cpu_ms();
      if (!fused) return fail(fused.error().message);
      var.cpu_ms[0].push_back(c1 - c0);
      var.cpu_ms[1].push_back(c2 - c1);
      var.max_model = std::max(var.max_model, fused->model_points);
      const auto fd = eval::depth_deviation(gt, fused->depth_m, voi);
      if (i >= first_scored) var.fused.add(fd);
      if (i >= first_scored && p.has("--breakdown")) {
        var.breakdown.add(gt, fused->depth_m,
                          eval::depth_from_disparity(disp->disparity, g.f_px, g.baseline_m), voi, truth);
      }
      std::printf("  | %s fused %.2f %% cov %.1f %%  model %zu conf %zu dyn %zu  superpixels %d/%d",
                  var.name.c_str(), 100 * fd.mean(), 100 * fd.coverage(), fused->model_points,
                  fused->confident_points, fused->dynamic_points, dyn->dynamic_superpixels, dyn->superpixels);
      if (!truth.empty()) {
        const eval::DynamicScore ds = eval::dynamic_score(truth, dyn->dynamic, voi);
        var.dynamics.add(ds);
        std::printf("  dyn recall %.1f %% (%lld px) fp %.2f %%", 100 * ds.recall(), ds.dynamic_pixels,
                    100 * ds.false_positive_rate());
      }
    }
    std::printf("\n");
  }
  if (n <= first_scored) return fail("need more than " + std::to_string(first_scored) + " frames");
  std::printf("motion: %s", use_gt_motion ? "ground truth\n" : "egomotion stage");
  if (!use_gt_motion) {
    std::printf(", %zu failed estimates, median %.2f ms\n", motion_failures,
                egomotion.stats().percentile_ms(50));
  }
  for (const Variant& var : variants) {
    std::printf(
        "[%s] depth over frames %zu..%zu, gt pixels in the VOI: single-frame %.2f %% (coverage %.1f %%), "
        "fused %.2f %% (coverage %.1f %%), ratio %.3f\n",
        var.name.c_str(), first_scored, n - 1, 100 * single_total.mean(), 100 * single_total.coverage(),
        100 * var.fused.mean(), 100 * var.fused.coverage(),
        single_total.mean() > 0 ? var.fused.mean() / single_total.mean() : 0.0);
    if (setup) {
      std::printf(
          "[%s] dynamics over frames 1..%zu, gt pixels in the VOI: recall %.1f %% of %lld dynamic px, "
          "false positives %.2f %% of %lld static px\n",
          var.name.c_str(), n - 1, 100 * var.dynamics.recall(), var.dynamics.dynamic_pixels,
          100 * var.dynamics.false_positive_rate(), var.dynamics.static_pixels);
    }
    std::printf("[%s] max model points %zu\n", var.name.c_str(), var.max_model);
    if (p.has("--breakdown")) var.breakdown.print(var.name);
    const pipeline::StageBase* timed[2] = {var.stages.dynamics.get(), var.stages.fusion.get()};
    std::vector<double> sum_ms;
    for (std::size_t k = 0; k < var.cpu_ms[0].size(); ++k)
      sum_ms.push_back(var.cpu_ms[0][k] + var.cpu_ms[1][k]);
    for (int k = 0; k < 2; ++k) {
      const pipeline::StageBase* st = timed[k];
      std::printf(
          "[%s] %s: wall median %.2f ms, p95 %.2f ms; thread CPU median %.2f ms, p95 %.2f ms; over %llu "
          "frames\n",
          var.name.c_str(), st->name().c_str(), st->stats().percentile_ms(50), st->stats().percentile_ms(95),
          percentile(var.cpu_ms[k], 50), percentile(var.cpu_ms[k], 95),
          static_cast<unsigned long long>(st->stats().runs()));
    }
    std::printf("[%s] dynamics + fusion: thread CPU median %.2f ms, p95 %.2f ms\n", var.name.c_str(),
                percentile(sum_ms, 50), percentile(sum_ms, 95));
  }
  return 0;
}

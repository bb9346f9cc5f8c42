// sov-eval-fusion: runs rectify + disparity + the dynamics and fusion stages over a simulated
// recording with ground-truth motion and scores the fused depth against the single-frame depth,
// and the dynamic masks against the simulator's per-pixel object ids.

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/cli.h"
#include "sov/eval/fusion_metrics.h"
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
  T.linear() = Eigen::Quaterniond(s.q_wxyz[0], s.q_wxyz[1], s.q_wxyz[2], s.q_wxyz[3]).normalized().toRotationMatrix();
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

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size() - 1) + 0.5)];
}

int fail(const std::string& message) {
  std::cerr << "sov-eval-fusion: " << message << "\n";
  return cli::kUsageExit;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-eval-fusion", "--recording REC [--frames N] [--motion gt] [--scenario NAME --seed N]",
      "Runs RectifyStage and DisparityStage (default DisparityConfig), then the dynamics and fusion\n"
      "stages (default FusionConfig) with the ground-truth motion of REC/gt/poses.csv. Prints the mean\n"
      "relative deviation |z - z_gt| / z_gt of the single-frame depth f*b/d and of the fused depth, and\n"
      "their coverage, over the ground-truth pixels inside the fusion's volume of interest (camera\n"
      "frame), from the frame where points can first be confident on. With --scenario and --seed (the\n"
      "sov-sim arguments that made REC) it re-renders the object ids and prints the dynamic recall on\n"
      "the dynamic objects' pixels and the false-positive rate on static pixels, inside the VOI, from\n"
      "the second frame on. Then the stages' median and p95 time. Exit 2 on a bad input.");
  p.add_option("--recording", "REC", "recording folder with gt/poses.csv and gt/depth");
  p.add_option("--frames", "N", "process at most N frames (default: all)");
  p.add_option("--motion", "SOURCE", "where the motion comes from; only 'gt' for now");
  p.add_option("--scenario", "NAME", "sov-sim scenario of REC, for the dynamic-object truth");
  p.add_option("--seed", "N", "sov-sim seed of REC");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--recording")) return fail("--recording is required");
  if (p.value("--motion") && *p.value("--motion") != "gt") return fail("--motion: only 'gt' is supported");
  auto frames_opt = p.int_value("--frames", 1, 1000000);
  if (!frames_opt) return fail(frames_opt.error().message);
  auto seed_opt = p.int_value("--seed", 0, std::int64_t{1} << 62);
  if (!seed_opt) return fail(seed_opt.error().message);
  if (p.has("--scenario") != seed_opt->has_value()) return fail("--scenario and --seed go together");

  auto rec = recording::RecordingReader::open(*p.value("--recording"));
  if (!rec) return fail(rec.error().message);
  const std::size_t n = std::min<std::size_t>(rec->frame_count(), frames_opt->value_or(1000000));
  if (rec->gt_poses().size() < n) return fail("the recording has fewer gt poses than frames");

  std::optional<sim::SimSetup> setup;
  if (seed_opt->has_value()) {
    sim::SimOptions so;
    so.scenario = *p.value("--scenario");
    so.seed = static_cast<std::uint64_t>(**seed_opt);
    so.frames = static_cast<int>(rec->frame_count());
    so.width = rec->calibration().image_width;
    so.height = rec->calibration().image_height;
    so.out = "unused";
    auto su = sim::make_setup(so);
    if (!su) return fail(su.error().message);
    setup = std::move(*su);
  }

  pipeline::RectifyStage rectify(rec->calibration(), 1e9);
  pipeline::DisparityStage disparity(pipeline::DisparityConfig{}, 1e9);
  const fusion::FusionConfig config;
  fusion::FusionStages stages = fusion::make_fusion_stages(config, 1e9, 1e9);
  pipeline::StageRunner runner;
  const eval::CameraBox box{-config.voi.left_m, config.voi.right_m, -config.voi.up_m,
                            config.voi.down_m,  -config.voi.back_m, config.voi.front_m};
  const std::size_t first_scored = config.min_confidence - 1u;
  eval::DepthDeviation single_total, fused_total;
  eval::DynamicScore dyn_total;
  std::size_t max_model = 0;
  std::vector<double> cpu_ms[2];

  Eigen::Isometry3d T_world_prev = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    auto images = rec->load_frame(i);
    if (!images) return fail(images.error().message);
    pipeline::StereoFrame sf;
    sf.t = images->t;
    sf.index = static_cast<std::int64_t>(i);
    sf.left = images->left;
    sf.right = images->right;
    pipeline::FrameTimings timings;
    auto rect = runner.run(rectify, sf, timings);
    if (!rect) return fail(rect.error().message);
    auto disp = runner.run(disparity, *rect, timings);
    if (!disp) return fail(disp.error().message);

    const Eigen::Isometry3d T_world_curr = to_isometry(rec->gt_poses()[i]);
    pipeline::MotionEstimate motion;
    motion.t = sf.t;
    motion.index = sf.index;
    if (i > 0) {
      motion.T_curr_prev = T_world_curr.inverse() * T_world_prev;
      motion.confidence = 1;
      motion.source = pipeline::MotionSource::kVision;
    }
    T_world_prev = T_world_curr;

    const fusion::FusionInput in{&*rect, &*disp, &motion};
    const double c0 = thread_cpu_ms();
    auto dyn = runner.run(*stages.dynamics, in, timings);
    const double c1 = thread_cpu_ms();
    if (!dyn) return fail(dyn.error().message);
    auto fused = runner.run(*stages.fusion, fusion::FusionStageInput{in, &*dyn}, timings);
    const double c2 = thread_cpu_ms();
    if (!fused) return fail(fused.error().message);
    cpu_ms[0].push_back(c1 - c0);
    cpu_ms[1].push_back(c2 - c1);
    max_model = std::max(max_model, fused->model_points);

    auto gt_mm = rec->load_gt_depth(i);
    if (!gt_mm) return fail(gt_mm.error().message);
    if (gt_mm->empty()) return fail("frame " + std::to_string(i) + " has no gt/depth");
    cv::Mat gt;
    gt_mm->convertTo(gt, CV_32F, 1e-3);
    const pipeline::RectifiedGeometry& g = rect->geometry;
    const cv::Mat voi = eval::box_mask(gt, g.f_px, g.cx, g.cy, box);
    const auto single = eval::depth_deviation(gt, eval::depth_from_disparity(disp->disparity, g.f_px, g.baseline_m), voi);
    const auto fd = eval::depth_deviation(gt, fused->depth_m, voi);
    std::optional<eval::DynamicScore> ds;
    if (setup && i > 0) {
      sim::RenderOptions ro;
      const sim::View view = sim::render_view(setup->scene, setup->scene.at(sim::sim_time_s(sf.t)), setup->camera,
                                              T_world_curr, ro);
      // The re-rendered depth must be the recording's: else --scenario/--seed are not REC's.
      cv::Mat diff;
      cv::absdiff(view.depth, gt, diff);
      if (static_cast<std::size_t>(cv::countNonZero(diff > 0.002f)) > gt.total() / 100) {
        return fail("--scenario/--seed do not reproduce REC's ground-truth depth");
      }
      cv::Mat truth = cv::Mat::zeros(gt.size(), CV_8UC1);
      for (int v = 0; v < gt.rows; ++v) {
        for (int u = 0; u < gt.cols; ++u) {
          const int id = view.ids.at<int>(v, u);
          if (id > 0 && setup->scene.objects[static_cast<std::size_t>(id - 1)].dynamic()) truth.at<std::uint8_t>(v, u) = 255;
        }
      }
      ds = eval::dynamic_score(truth, dyn->dynamic, voi);
      dyn_total.add(*ds);
    }
    std::printf("frame %3zu  single %.2f %% cov %.1f %%  fused %.2f %% cov %.1f %%  model %zu conf %zu dyn %zu  "
                "superpixels %d/%d",
                i, 100 * single.mean(), 100 * single.coverage(), 100 * fd.mean(), 100 * fd.coverage(),
                fused->model_points, fused->confident_points, fused->dynamic_points, dyn->dynamic_superpixels,
                dyn->superpixels);
    if (ds) {
      std::printf("  dyn recall %.1f %% (%lld px) fp %.2f %%", 100 * ds->recall(), ds->dynamic_pixels,
                  100 * ds->false_positive_rate());
    }
    std::printf("\n");
    if (i >= first_scored) {
      single_total.add(single);
      fused_total.add(fd);
    }
  }
  if (n <= first_scored) return fail("need more than " + std::to_string(first_scored) + " frames");
  std::printf("depth over frames %zu..%zu, gt pixels in the VOI: single-frame %.2f %% (coverage %.1f %%), "
              "fused %.2f %% (coverage %.1f %%), ratio %.3f\n",
              first_scored, n - 1, 100 * single_total.mean(), 100 * single_total.coverage(), 100 * fused_total.mean(),
              100 * fused_total.coverage(), single_total.mean() > 0 ? fused_total.mean() / single_total.mean() : 0.0);
  if (setup) {
    std::printf("dynamics over frames 1..%zu, gt pixels in the VOI: recall %.1f %% of %lld dynamic px, "
                "false positives %.2f %% of %lld static px\n",
                n - 1, 100 * dyn_total.recall(), dyn_total.dynamic_pixels, 100 * dyn_total.false_positive_rate(),
                dyn_total.static_pixels);
  }
  std::printf("max model points %zu\n", max_model);
  const pipeline::StageBase* timed[2] = {stages.dynamics.get(), stages.fusion.get()};
  for (int k = 0; k < 2; ++k) {
    const pipeline::StageBase* s = timed[k];
    std::printf("%s: wall median %.2f ms, p95 %.2f ms; thread CPU median %.2f ms, p95 %.2f ms; over %llu frames\n",
                s->name().c_str(), s->stats().percentile_ms(50), s->stats().percentile_ms(95), percentile(cpu_ms[k], 50),
                percentile(cpu_ms[k], 95), static_cast<unsigned long long>(s->stats().runs()));
  }
  return 0;
}

// A long simulated walk at a small resolution: the model stays capped and its size flat.

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "sov/fusion/fusion_stages.h"
#include "sov/fusion/global_model.h"
#include "sov/pipeline/disparity_stage.h"
#include "sov/sim/renderer.h"
#include "sov/sim/simulator.h"

namespace sov::fusion {
namespace {

TEST(FusionLongRun, ModelSizeStaysBoundedOverAWalk) {
  sim::SimOptions o;
  o.scenario = "people_crossing";
  o.seed = 3;
  o.frames = 320;
  o.width = 320;
  o.height = 180;
  o.out = "unused";
  auto setup = sim::make_setup(o);
  ASSERT_TRUE(setup.ok()) << setup.error().message;
  pipeline::DisparityConfig dc;
  dc.num_disparities = 32;  // f*b = 26 px m at 320 px: 0.8 m
  pipeline::DisparityStage disparity(dc, 1e9);
  FusionStages s = make_fusion_stages(FusionConfig{}, 1e9, 1e9);
  const sim::CameraModel& cam = setup->camera;

  std::vector<std::size_t> sizes;
  std::size_t capacity = 0;
  Eigen::Isometry3d T_world_prev = Eigen::Isometry3d::Identity();
  for (int k = 0; k < o.frames; ++k) {
    const TimestampNs t = sim::frame_timestamp(k);
    const double ts = sim::sim_time_s(t);
    const Eigen::Isometry3d T_world_cam = setup->trajectory.at(ts).T_world_cam();
    sim::View left, right;
    sim::render_stereo(setup->scene, setup->scene.at(ts), cam, T_world_cam, 0,
                       100 + static_cast<std::uint64_t>(k), &left, &right);
    pipeline::RectifiedFrame rect;
    rect.t = t;
    rect.index = k;
    rect.left = left.grey;
    rect.left_grey = left.grey;
    rect.right_grey = right.grey;
    rect.geometry = {cam.f_px, cam.cx, cam.cy, cam.baseline_m, cv::Size(cam.width, cam.height)};
    auto disp = disparity.process(rect);
    ASSERT_TRUE(disp.ok()) << disp.error().message;
    pipeline::MotionEstimate motion;
    motion.index = k;
    motion.t = t;
    if (k > 0) {
      motion.T_curr_prev = T_world_cam.inverse() * T_world_prev;
      motion.confidence = 1;
      motion.source = pipeline::MotionSource::kVision;
    }
    T_world_prev = T_world_cam;
    const FusionInput in{&rect, &*disp, &motion};
    auto dyn = s.dynamics->process(in);
    ASSERT_TRUE(dyn.ok()) << dyn.error().message;
    auto fused = s.fusion->process(FusionStageInput{in, &*dyn});
    ASSERT_TRUE(fused.ok()) << fused.error().message;
    capacity = s.fusion->model().capacity();
    ASSERT_LE(fused->model_points, capacity);
    ASSERT_LE(fused->points.size(), fused->model_points);
    sizes.push_back(fused->model_points);
  }
  const auto max_in = [&](int a, int b) { return *std::max_element(sizes.begin() + a, sizes.begin() + b); };
  const std::size_t early = max_in(20, 120), late = max_in(220, 320);
  EXPECT_GT(early, 0u);
  // Flat: the last 100 frames hold no more points than frames 20..120 did, give or take a quarter
  // (the scene changes as the walker goes), and the cap is a fixed multiple of the pixels.
  EXPECT_LE(late, early + early / 4) << "early max " << early << ", late max " << late;
  EXPECT_LE(capacity, static_cast<std::size_t>(1.25 * o.width * o.height) + 1);
  std::printf("model points: max over frames 20-119 %zu, 220-319 %zu, capacity %zu\n", early, late, capacity);
}

}  // namespace
}  // namespace sov::fusion

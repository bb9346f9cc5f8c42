// Fusion and dynamics on synthetic frames with exact geometry: fronto-parallel textured planes
// seen by a 160x120 rig (f = 100 px, b = 0.15 m, so z = 15 / d).

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sov/fusion/fusion_stages.h"
#include "sov/fusion/global_model.h"
#include "test_support.h"

namespace sov::fusion {
namespace {

constexpr int kW = 160, kH = 120;
constexpr double kF = 100, kB = 0.15;

pipeline::RectifiedGeometry geometry() {
  pipeline::RectifiedGeometry g;
  g.f_px = kF;
  g.cx = kW / 2.0;
  g.cy = kH / 2.0;
  g.baseline_m = kB;
  g.size = cv::Size(kW, kH);
  return g;
}

/// One synthetic frame: grey image, disparity and motion, owned together.
struct Frame {
  pipeline::RectifiedFrame rect;
  pipeline::DisparityFrame disp;
  pipeline::MotionEstimate motion;
  FusionInput input() const { return {&rect, &disp, &motion}; }
};

Frame make_frame(std::int64_t index, const cv::Mat& grey, const cv::Mat& disparity,
                 const Eigen::Isometry3d& T_curr_prev = Eigen::Isometry3d::Identity(),
                 double confidence = 1) {
  Frame f;
  f.rect.t = 1000 + index;
  f.rect.index = index;
  f.rect.left = grey;
  f.rect.left_grey = grey;
  f.rect.geometry = geometry();
  f.disp.t = f.rect.t;
  f.disp.index = index;
  f.disp.disparity = disparity;
  f.disp.geometry = f.rect.geometry;
  f.motion.t = f.rect.t;
  f.motion.index = index;
  if (index > 0) {
    f.motion.T_curr_prev = T_curr_prev;
    f.motion.confidence = confidence;
    f.motion.source = pipeline::MotionSource::kVision;
  }
  return f;
}

cv::Mat plane_disparity(double z_m) {
  return cv::Mat(kH, kW, CV_32FC1, cv::Scalar(kF * kB / z_m));
}

/// Runs both stages on one frame, as the pipeline does.
Result<FusedFrame> run(FusionStages& s, const Frame& f, DynamicMap* dyn_out = nullptr) {
  auto dyn = s.dynamics->process(f.input());
  if (!dyn) return dyn.error();
  if (dyn_out != nullptr) *dyn_out = *dyn;
  return s.fusion->process(FusionStageInput{f.input(), &*dyn});
}

double mean_relative_deviation(const cv::Mat& depth, double z_true, double* coverage) {
  double sum = 0;
  int n = 0;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0) continue;
      sum += std::abs(z - z_true) / z_true;
      ++n;
    }
  }
  if (coverage != nullptr) *coverage = static_cast<double>(n) / static_cast<double>(depth.total());
  return n > 0 ? sum / n : 0;
}

TEST(Fusion, RepeatedNoisyMeasurementsOfAStaticPlaneReduceTheDeviation) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 3);
  const double z_true = 3.0;  // d = 5 px
  cv::RNG rng(7);
  double single_sum = 0, fused_sum = 0, fused_cov = 0;
  int scored = 0;
  for (int k = 0; k < 15; ++k) {
    cv::Mat noise(kH, kW, CV_32FC1);
    rng.fill(noise, cv::RNG::NORMAL, 0, 0.15);  // px: about 9 cm at 3 m
    const cv::Mat disparity = plane_disparity(z_true) + noise;
    const Frame f = make_frame(k, grey, disparity);
    auto out = run(s, f);
    ASSERT_TRUE(out.ok()) << out.error().message;
    if (k < 6) continue;
    cv::Mat single(kH, kW, CV_32FC1);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u)
        single.at<float>(v, u) = static_cast<float>(kF * kB / disparity.at<float>(v, u));
    }
    double cov = 0;
    single_sum += mean_relative_deviation(single, z_true, nullptr);
    fused_sum += mean_relative_deviation(out->depth_m, z_true, &cov);
    fused_cov += cov;
    ++scored;
  }
  const double single = single_sum / scored, fused = fused_sum / scored;
  EXPECT_GT(fused_cov / scored, 0.9);
  // Averaging >= 6 independent measurements: the deviation drops by ~sqrt(6) and more.
  EXPECT_LT(fused, 0.5 * single) << "single " << single << " fused " << fused;
}

TEST(Fusion, ConfidenceGrowsByOneAFrame) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 4);
  std::size_t first_count = 0;
  for (int k = 0; k < 8; ++k) {
    auto out = run(s, make_frame(k, grey, plane_disparity(2.5)));
    ASSERT_TRUE(out.ok()) << out.error().message;
    const auto& pts = s.fusion->model().points();
    ASSERT_FALSE(pts.empty());
    if (k == 0) first_count = pts.size();
    EXPECT_EQ(pts.size(), first_count);
    for (const ModelPoint& p : pts) ASSERT_EQ(p.confidence, k + 1) << "frame " << k;
    // Points count from the frame they reach min_confidence (5) on.
    EXPECT_EQ(out->confident_points, k + 1 >= 5 ? pts.size() : 0u);
    EXPECT_EQ(cv::countNonZero(out->depth_m) > 0, k + 1 >= 5);
  }
}

TEST(Fusion, SoftResetDropsPointsThatLeaveTheVolumeOfInterest) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 5);
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(run(s, make_frame(k, grey, plane_disparity(4.0))).ok());
  ASSERT_GT(s.fusion->model().points().size(), 0u);
  // The camera steps 1.5 m back: the plane is now 5.5 m ahead, beyond the VOI's 5 m front, and
  // nothing new is measured.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 1.5);
  const cv::Mat none = cv::Mat::zeros(kH, kW, CV_32FC1);
  auto out = run(s, make_frame(6, grey, none, T));
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out->model_points, 0u);
  EXPECT_GT(s.fusion->model().last_stats().dropped_voi, 0u);
}

TEST(Fusion, SoftResetDropsPointsNotConfirmedWithinTenFrames) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 6);
  // Left half: measured once, on frame 0. Right half: measured on frames 0..4 (confirmed).
  cv::Mat d0 = plane_disparity(3.0);
  cv::Mat right_only = plane_disparity(3.0);
  right_only.colRange(0, kW / 2).setTo(0);
  const cv::Mat none = cv::Mat::zeros(kH, kW, CV_32FC1);
  for (int k = 0; k <= 12; ++k) {
    const cv::Mat& d = k == 0 ? d0 : (k <= 4 ? right_only : none);
    auto out = run(s, make_frame(k, grey, d));
    ASSERT_TRUE(out.ok()) << out.error().message;
    std::size_t left = 0, right = 0;
    for (const ModelPoint& p : s.fusion->model().points()) (p.p_cam.x() < 0 ? left : right) += 1;
    EXPECT_GT(right, 0u) << "frame " << k;
    if (k < 10) {
      EXPECT_GT(left, 0u) << "frame " << k;
    } else {
      EXPECT_EQ(left, 0u) << "frame " << k;
    }
  }
}

TEST(Fusion, LowConfidenceMotionDoesNotCorruptTheModel) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 8);
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(run(s, make_frame(k, grey, plane_disparity(3.0))).ok());
  // A wrong motion (1 m sideways) flagged as untrusted: the model is reset, not moved by it, so
  // no confident point stands where the plane is not.
  Eigen::Isometry3d wrong = Eigen::Isometry3d::Identity();
  wrong.translation() = Eigen::Vector3d(1.0, 0, 0.5);
  auto out = run(s, make_frame(6, grey, plane_disparity(3.0), wrong, 0.05));
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_TRUE(out->model_reset);
  EXPECT_EQ(out->confident_points, 0u);
  for (const ModelPoint& p : s.fusion->model().points()) ASSERT_NEAR(p.p_cam.z(), 3.0, 1e-3);
  // The next trusted frames rebuild the confident model at the right depth.
  for (int k = 7; k < 12; ++k) {
    out = run(s, make_frame(k, grey, plane_disparity(3.0)));
    ASSERT_TRUE(out.ok());
  }
  double cov = 0;
  EXPECT_LT(mean_relative_deviation(out->depth_m, 3.0, &cov), 1e-3);
  EXPECT_GT(cov, 0.95);
  // MotionSource::kNone after the first frame is not trusted either.
  Frame none = make_frame(12, grey, plane_disparity(3.0));
  none.motion.source = pipeline::MotionSource::kNone;
  out = run(s, none);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->model_reset);
}

/// A static textured background at 4 m and a textured square at 2 m whose left edge is at x0 px.
void square_scene(int x0, cv::Mat* grey, cv::Mat* disparity, cv::Mat* truth) {
  static const cv::Mat background = test::textured_image(kW, kH, 11);
  static const cv::Mat square_tex = test::textured_image(40, 40, 12);
  *grey = background.clone();
  *disparity = plane_disparity(4.0);
  *truth = cv::Mat::zeros(kH, kW, CV_8UC1);
  const int y0 = 40, side = 40;
  for (int v = y0; v < y0 + side; ++v) {
    for (int u = std::max(0, x0); u < std::min(kW, x0 + side); ++u) {
      grey->at<std::uint8_t>(v, u) = square_tex.at<std::uint8_t>(v - y0, u - x0);
      disparity->at<float>(v, u) = static_cast<float>(kF * kB / 2.0);
      truth->at<std::uint8_t>(v, u) = 255;
    }
  }
}

struct DynScore {
  double recall = 0, false_positive = 0;
};

DynScore score(const cv::Mat& truth, const cv::Mat& marked) {
  const int dyn = cv::countNonZero(truth), stat = static_cast<int>(truth.total()) - dyn;
  const int hit = cv::countNonZero(truth & marked), fp = cv::countNonZero(~truth & marked);
  return {static_cast<double>(hit) / dyn, static_cast<double>(fp) / stat};
}

TEST(Dynamics, AMovingSquareIsDynamicAndTheBackgroundStatic) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  for (int k = 0; k < 14; ++k) {
    cv::Mat grey, disparity, truth;
    square_scene(20 + 6 * k, &grey, &disparity, &truth);
    DynamicMap dyn;
    auto out = run(s, make_frame(k, grey, disparity), &dyn);
    ASSERT_TRUE(out.ok()) << out.error().message;
    EXPECT_LE(dyn.superpixels, FusionConfig{}.max_superpixels);
    if (k < 3) continue;  // it takes a frame or two to see the motion
    const DynScore sc = score(truth, dyn.dynamic);
    EXPECT_GE(sc.recall, 0.9) << "frame " << k;
    EXPECT_LE(sc.false_positive, 0.05) << "frame " << k;
    // Dynamic points join the segmentation set though they are not confident.
    std::size_t dynamic_points = 0;
    for (const SegmentationPoint& p : out->points) dynamic_points += p.dynamic ? 1 : 0;
    EXPECT_GT(dynamic_points, 0u);
  }
}

TEST(Dynamics, AnObjectThatStopsBecomesStatic) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  int k = 0;
  double recall_moving = 0;
  for (; k < 8; ++k) {
    cv::Mat grey, disparity, truth;
    square_scene(20 + 6 * k, &grey, &disparity, &truth);
    DynamicMap dyn;
    ASSERT_TRUE(run(s, make_frame(k, grey, disparity), &dyn).ok());
    recall_moving = score(truth, dyn.dynamic).recall;
  }
  ASSERT_GE(recall_moving, 0.9);
  cv::Mat grey, disparity, truth;
  square_scene(20 + 6 * (k - 1), &grey, &disparity, &truth);
  DynamicMap dyn;
  Result<FusedFrame> out = FusedFrame{};
  for (int stopped = 0; stopped < 12; ++stopped, ++k) {
    out = run(s, make_frame(k, grey, disparity), &dyn);
    ASSERT_TRUE(out.ok());
  }
  EXPECT_LE(score(truth, dyn.dynamic).recall, 0.05);
  // Its points have gained confidence: the stopped square is in the fused depth.
  int square_depth = 0;
  for (int v = 40; v < 80; ++v) {
    for (int u = 20 + 6 * 7; u < 60 + 6 * 7; ++u)
      square_depth += std::abs(out->depth_m.at<float>(v, u) - 2.0f) < 1e-3f;
  }
  EXPECT_GT(square_depth, 40 * 40 * 9 / 10);
}

TEST(Fusion, BadInputIsAnError) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 9);
  Frame f = make_frame(0, grey, plane_disparity(3.0));
  FusionInput in = f.input();
  in.disparity = nullptr;
  EXPECT_FALSE(s.dynamics->process(in).ok());
  EXPECT_FALSE(s.fusion->process(FusionStageInput{in, nullptr}).ok());
  in = f.input();
  in.frame = nullptr;
  EXPECT_FALSE(s.dynamics->process(in).ok());

  Frame small = make_frame(0, grey, cv::Mat(kH / 2, kW / 2, CV_32FC1, cv::Scalar(5)));
  auto r = s.dynamics->process(small.input());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(r.error().message.find("size"), std::string::npos) << r.error().message;

  Frame wrong_type = make_frame(0, grey, cv::Mat(kH, kW, CV_16UC1, cv::Scalar(5)));
  EXPECT_FALSE(s.fusion->process(FusionStageInput{wrong_type.input(), nullptr}).ok());

  // A dynamic map of another frame.
  Frame f1 = make_frame(1, grey, plane_disparity(3.0));
  auto dyn0 = s.dynamics->process(f.input());
  ASSERT_TRUE(dyn0.ok());
  EXPECT_FALSE(s.fusion->process(FusionStageInput{f1.input(), &*dyn0}).ok());
  // A good frame still works afterwards.
  EXPECT_TRUE(s.fusion->process(FusionStageInput{f.input(), &*dyn0}).ok());
}

TEST(Fusion, HalfResolutionModelHoldsOnePointPerBlockAndDrawsTheDepthAtInputSize) {
  FusionConfig config;
  ASSERT_EQ(config.model_downscale, 2);
  FusionStages s = make_fusion_stages(config, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 13);
  Result<FusedFrame> out = FusedFrame{};
  for (int k = 0; k < 5; ++k) {
    out = run(s, make_frame(k, grey, plane_disparity(3.0)));
    ASSERT_TRUE(out.ok()) << out.error().message;
    // One point per 2x2 block, nothing more.
    EXPECT_EQ(s.fusion->model().points().size(), static_cast<std::size_t>(kW / 2 * kH / 2)) << "frame " << k;
  }
  EXPECT_EQ(s.fusion->model().model_size(), cv::Size(kW / 2, kH / 2));
  ASSERT_EQ(out->depth_m.size(), cv::Size(kW, kH));
  double cov = 0;
  EXPECT_LT(mean_relative_deviation(out->depth_m, 3.0, &cov), 1e-4);
  EXPECT_EQ(cov, 1.0);
  // The segmentation set's pixels are input pixels, each near the centre of its block.
  ASSERT_EQ(out->points.size(), static_cast<std::size_t>(kW / 2 * kH / 2));
  for (const SegmentationPoint& p : out->points) {
    ASSERT_TRUE(p.pixel.x >= 0 && p.pixel.x < kW && p.pixel.y >= 0 && p.pixel.y < kH);
    const float u = static_cast<float>(kF * p.p_cam.x() / p.p_cam.z() + kW / 2.0);
    EXPECT_NEAR(p.pixel.x, u, 1.0);
  }
}

TEST(Fusion, AnOddSizedInputLeavesItsLastRowAndColumnEmpty) {
  constexpr int w = kW + 1, h = kH + 1;
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(w, h, 14);
  Result<FusedFrame> out = FusedFrame{};
  for (int k = 0; k < 5; ++k) {
    Frame f = make_frame(k, grey, cv::Mat(h, w, CV_32FC1, cv::Scalar(kF * kB / 3.0)));
    f.rect.geometry.size = cv::Size(w, h);
    f.disp.geometry = f.rect.geometry;
    out = run(s, f);
    ASSERT_TRUE(out.ok()) << out.error().message;
  }
  ASSERT_EQ(out->depth_m.size(), cv::Size(w, h));
  EXPECT_EQ(cv::countNonZero(out->depth_m.col(w - 1)), 0);
  EXPECT_EQ(cv::countNonZero(out->depth_m.row(h - 1)), 0);
  EXPECT_EQ(cv::countNonZero(out->depth_m(cv::Rect(0, 0, w - 1, h - 1))), (w - 1) * (h - 1));
}

TEST(Fusion, ABlockAcrossADepthEdgeGivesNoMeasurement) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 15);
  // Left of column 81 a plane at 2 m, from it on one at 3 m: the blocks of columns 80-81 straddle
  // the edge (7.5 against 5 px).
  cv::Mat d = plane_disparity(3.0);
  d.colRange(0, 81).setTo(kF * kB / 2.0);
  ASSERT_TRUE(run(s, make_frame(0, grey, d)).ok());
  // A model pixel u_m is the input block whose centre is u = 2 u_m + 0.5: blocks 39 and 41 (centres
  // 78.5, 82.5) have points, block 40 (80.5) none.
  int at_39 = 0, at_40 = 0, at_41 = 0;
  for (const ModelPoint& p : s.fusion->model().points()) {
    ASSERT_TRUE(std::abs(p.p_cam.z() - 2.0f) < 1e-3f || std::abs(p.p_cam.z() - 3.0f) < 1e-3f) << p.p_cam.z();
    const double u = kF * p.p_cam.x() / p.p_cam.z() + kW / 2.0;
    at_39 += std::abs(u - 78.5) < 0.01;
    at_40 += std::abs(u - 80.5) < 0.5;
    at_41 += std::abs(u - 82.5) < 0.01;
  }
  EXPECT_EQ(at_39, kH / 2);
  EXPECT_EQ(at_40, 0);
  EXPECT_EQ(at_41, kH / 2);
}

TEST(Fusion, AnOutputStillHeldIsNeverOverwritten) {
  FusionStages s = make_fusion_stages(FusionConfig{}, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 16);
  std::vector<cv::Mat> held_depth, held_dynamic, copies_depth, copies_dynamic;
  for (int k = 0; k < 10; ++k) {
    DynamicMap dyn;
    auto out = run(s, make_frame(k, grey, plane_disparity(2.0 + 0.1 * k)), &dyn);
    ASSERT_TRUE(out.ok()) << out.error().message;
    if (k % 2 == 0) {  // every other frame's outputs are kept, the others dropped at once
      held_depth.push_back(out->depth_m);
      copies_depth.push_back(out->depth_m.clone());
      held_dynamic.push_back(dyn.dynamic);
      copies_dynamic.push_back(dyn.dynamic.clone());
    }
  }
  // The kept depths differ from frame to frame: an overwrite would show.
  ASSERT_GT(cv::norm(copies_depth[3], copies_depth[4], cv::NORM_INF), 0.0);
  for (std::size_t i = 0; i < held_depth.size(); ++i) {
    EXPECT_EQ(cv::norm(held_depth[i], copies_depth[i], cv::NORM_INF), 0.0) << "kept frame " << 2 * i;
    EXPECT_EQ(cv::norm(held_dynamic[i], copies_dynamic[i], cv::NORM_INF), 0.0) << "kept frame " << 2 * i;
  }
}

TEST(Fusion, TheFullResolutionModelStillWorks) {
  FusionConfig config;
  config.model_downscale = 1;
  FusionStages s = make_fusion_stages(config, 100, 100);
  const cv::Mat grey = test::textured_image(kW, kH, 17);
  Result<FusedFrame> out = FusedFrame{};
  for (int k = 0; k < 5; ++k) {
    out = run(s, make_frame(k, grey, plane_disparity(2.5)));
    ASSERT_TRUE(out.ok()) << out.error().message;
  }
  EXPECT_EQ(out->model_points, static_cast<std::size_t>(kW * kH));
  double cov = 0;
  EXPECT_LT(mean_relative_deviation(out->depth_m, 2.5, &cov), 1e-4);
  EXPECT_EQ(cov, 1.0);
}

TEST(Fusion, BadModelDownscaleIsAnError) {
  for (const int bad : {0, 3, -1}) {
    FusionConfig config;
    config.model_downscale = bad;
    FusionStages s = make_fusion_stages(config, 100, 100);
    const Frame f = make_frame(0, test::textured_image(kW, kH, 18), plane_disparity(3.0));
    auto r = s.dynamics->process(f.input());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
    EXPECT_NE(r.error().message.find("model_downscale"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace sov::fusion

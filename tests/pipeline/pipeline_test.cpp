#include <opencv2/imgproc.hpp>

#include "sov/pipeline/pipeline.h"
#include "test_support.h"

namespace sov::pipeline {
namespace {

class CountingStage final : public Stage<int, int> {
 public:
  CountingStage() : Stage("count", 5.0) {}
  Result<int> process(const int& in) override {
    if (fail) return make_error(ErrorCode::kInternal, "told to fail");
    if (spin_ms > 0) {
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration<double, std::milli>(spin_ms);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    return in + 1;
  }
  bool fail = false;
  double spin_ms = 0;
};

TEST(StageRunner, MeasuresEveryRunAndReportsHealth) {
  CountingStage stage;
  StageRunner runner;
  FrameTimings t1;
  auto r = runner.run(stage, 1, t1);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 2);
  ASSERT_EQ(t1.stages_ms.size(), 1u);
  EXPECT_EQ(t1.stages_ms[0].first, "count");
  EXPECT_EQ(t1.health, Health::kOk);
  EXPECT_EQ(stage.health(), Health::kOk);

  stage.spin_ms = 8.0;  // over the 5 ms budget
  FrameTimings t2;
  ASSERT_TRUE(runner.run(stage, 1, t2).ok());
  EXPECT_GE(t2.stages_ms[0].second, 8.0);
  EXPECT_EQ(t2.health, Health::kDegraded);
  EXPECT_EQ(stage.health(), Health::kDegraded);
  EXPECT_EQ(stage.stats().overruns(), 1u);

  stage.spin_ms = 0;
  stage.fail = true;
  for (std::uint32_t i = 0; i < StageBase::kFaultAfterFailures; ++i) {
    FrameTimings t;
    EXPECT_FALSE(runner.run(stage, 1, t).ok());
    EXPECT_EQ(t.health, Health::kFault);
  }
  EXPECT_EQ(stage.health(), Health::kFault);
  EXPECT_EQ(stage.stats().failures(), StageBase::kFaultAfterFailures);
  stage.fail = false;
  FrameTimings t3;
  ASSERT_TRUE(runner.run(stage, 1, t3).ok());
  EXPECT_EQ(stage.health(), Health::kOk) << "a stage recovers when it succeeds again";
  EXPECT_EQ(stage.stats().runs(), 3u + StageBase::kFaultAfterFailures);
}

TEST(StageStats, PercentilesOfTheWindow) {
  StageStats s;
  for (int i = 1; i <= 100; ++i) s.record(i, true, false);
  EXPECT_NEAR(s.percentile_ms(50), 50.5, 1e-9);
  EXPECT_NEAR(s.percentile_ms(95), 95.05, 1e-9);
  EXPECT_EQ(s.max_ms(), 100);
}

TEST(Pipeline, RecoversAKnownConstantDisparity) {
  // A fronto-parallel textured plane: the right image is the left shifted by 12 px.
  const int w = 320, h = 120, shift = 12;
  cv::Mat left = test::textured_image(w + shift, h, 3);
  // right(u) = left(u + shift): a point at u in the left image is at u - shift in the right one.
  cv::Mat l = left.colRange(0, w).clone();
  cv::Mat r = left.colRange(shift, w + shift).clone();
  auto calib = recording::StereoCalibration::rectified_rig(w, h, 200.0, w / 2.0, h / 2.0, 0.15);
  PipelineConfig config;
  config.disparity.num_disparities = 32;
  Pipeline pipe(calib, config);
  PipelineOutput out = pipe.process({7, 0, l, r, {}});
  ASSERT_FALSE(out.error.has_value()) << out.error->message;
  ASSERT_EQ(out.disparity.disparity.size(), cv::Size(w, h));
  cv::Mat inner = out.disparity.disparity(cv::Rect(40, 10, w - 80, h - 20));
  cv::Mat valid = inner > 0;
  EXPECT_GT(cv::countNonZero(valid), inner.total() * 0.9);
  EXPECT_NEAR(cv::mean(inner, valid)[0], shift, 0.1);
  // Every stage ran, in the pipeline's order; the first frame has no motion yet.
  std::vector<std::string> names;
  for (const auto& [name, ms] : out.scene.stages_ms) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"rectify", "disparity", "egomotion", "dynamics", "fusion",
                                             "segmentation"}));
  ASSERT_TRUE(out.motion.has_value());
  EXPECT_EQ(out.motion->source, MotionSource::kNone);
  EXPECT_TRUE(out.T_world_cam0.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(out.fused_depth_m.size(), cv::Size(w, h));
  EXPECT_EQ(out.scene.t, 7);
}

TEST(Pipeline, RectifiesADistortedRigBeforeMatching) {
  // A rig that is not rectified: the stage builds maps; the output geometry comes from P1/P2.
  recording::StereoCalibration c;
  c.image_width = 160;
  c.image_height = 120;
  c.K0 = c.K1 = cv::Matx33d(150, 0, 80, 0, 150, 60, 0, 0, 1);
  c.D0 = (cv::Mat_<double>(1, 5) << -0.1, 0.01, 0, 0, 0);
  c.D1 = c.D0.clone();
  c.T = {-0.12, 0, 0};
  c.rectified = false;
  RectifyStage stage(c, 10.0);
  EXPECT_FALSE(stage.identity());
  EXPECT_NEAR(stage.geometry().baseline_m, 0.12, 1e-9);
  cv::Mat img = test::textured_image(160, 120, 5);
  auto out = stage.process({1, 0, img, img, {}});
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->left_grey.size(), cv::Size(160, 120));
  EXPECT_GT(cv::norm(out->left_grey, img, cv::NORM_L1), 0.0) << "undistortion must move pixels";
}

TEST(Pipeline, AWrongSizedFrameFailsTheRectifyStage) {
  auto calib = recording::StereoCalibration::rectified_rig(64, 48, 50, 32, 24, 0.1);
  Pipeline pipe(calib, {});
  cv::Mat img(10, 10, CV_8UC1, cv::Scalar(0));
  PipelineOutput out = pipe.process({1, 0, img, img, {}});
  ASSERT_TRUE(out.error.has_value());
  EXPECT_EQ(out.scene.health, Health::kFault);
  EXPECT_EQ(out.scene.stages_ms.size(), 1u) << "the stages after a failed one are skipped";
}

TEST(DisparityEncoding, FollowsTheKittiConvention) {
  cv::Mat d = (cv::Mat_<float>(1, 4) << 0.0f, 1.5f, 100.25f, 300.0f);
  cv::Mat u = encode_disparity_u16(d);
  EXPECT_EQ(u.at<std::uint16_t>(0), 0);
  EXPECT_EQ(u.at<std::uint16_t>(1), 384);
  EXPECT_EQ(u.at<std::uint16_t>(2), 25664);
  EXPECT_EQ(u.at<std::uint16_t>(3), 65535) << "saturates instead of wrapping";
}

}  // namespace
}  // namespace sov::pipeline

// Egomotion stage: exact-motion checks on simulated walks (sov-sim), the gyro fallback through
// blanked frames and the recovery after them, first frame, bad input, and the KITTI odometry clip.

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sov/datasets/import.h"
#include "sov/egomotion/egomotion_stage.h"
#include "sov/eval/trajectory_metrics.h"
#include "sov/recording/recording.h"
#include "sov/sim/simulator.h"
#include "test_support.h"

namespace sov::egomotion {
namespace {

using pipeline::MotionEstimate;
using pipeline::MotionSource;
using pipeline::RectifiedFrame;

/// How a frame is spoilt: uniform grey images, or a fast head turn's motion blur.
enum class Spoil { kBlank, kMotionBlur };

/// A simulated walk of `frames` frames, written once a process: rendering is the slow part, under
/// ASan especially. 640x360 (f = 350 px) keeps it short; the targets are for 1280x720, where
/// errors are smaller.
const recording::RecordingReader* walk(int frames) {
  static test::TempDir dir;
  static std::map<int, recording::RecordingReader> walks;
  if (auto it = walks.find(frames); it != walks.end()) return &it->second;
  sim::SimOptions o;
  o.scenario = "street";
  o.seed = 3;
  o.frames = frames;
  o.width = 640;
  o.height = 360;
  o.out = dir.path() / ("walk" + std::to_string(frames));
  if (!sim::write_recording(o).ok()) return nullptr;
  auto rec = recording::RecordingReader::open(o.out);
  if (!rec.ok()) return nullptr;
  return &walks.emplace(frames, std::move(*rec)).first->second;
}

class SimWalk : public ::testing::Test {
 protected:
  static constexpr int kFrames = 10;

  static void SetUpTestSuite() { rec_ = walk(kFrames); }

  void SetUp() override { ASSERT_NE(rec_, nullptr) << "the simulated walk could not be written"; }

  /// The rectified frame i of the walk, as RectifyStage hands it on for a rectified rig.
  static RectifiedFrame frame(std::size_t i) {
    auto images = rec_->load_frame(i);
    EXPECT_TRUE(images.ok());
    const recording::StereoCalibration& c = rec_->calibration();
    RectifiedFrame f;
    f.t = images->t;
    f.index = static_cast<std::int64_t>(i);
    f.left = images->left;
    auto grey = [](const cv::Mat& m) {
      cv::Mat g;
      if (m.channels() == 1) return m;
      cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
      return g;
    };
    f.left_grey = grey(images->left);
    f.right_grey = grey(images->right);
    f.geometry = {c.K0(0, 0), c.K0(0, 2), c.K0(1, 2), c.baseline_m(), c.image_size()};
    return f;
  }

  /// IMU samples with t in (from, to].
  static std::vector<recording::ImuSample> imu_between(TimestampNs from, TimestampNs to) {
    std::vector<recording::ImuSample> out;
    for (const auto& s : rec_->imu())
      if (s.t > from && s.t <= to) out.push_back(s);
    return out;
  }

  /// Ground-truth T_curr_prev of frame i.
  static Eigen::Isometry3d gt_motion(std::size_t i) {
    const auto gt = eval::to_timed_poses(rec_->gt_poses());
    return gt[i].T_world_cam0.inverse() * gt[i - 1].T_world_cam0;
  }

  struct Run {
    std::vector<MotionEstimate> estimates;
    eval::TrajectoryMetrics metrics;
    Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< the stage's estimate at the end
  };
  /// Runs the stage over the walk; `spoilt(i)` frames get uniform grey images or a motion blur.
  template <typename Spoilt>
  static Run run(bool with_imu, Spoilt spoilt, Spoil how = Spoil::kBlank) {
    EgomotionStage stage(EgomotionConfig{}, with_imu ? rec_->calibration().T_imu_cam0 : std::nullopt, 15.0);
    Run r;
    eval::TrajectoryAccumulator trajectory;
    for (std::size_t i = 0; i < rec_->frame_count(); ++i) {
      RectifiedFrame f = frame(i);
      if (spoilt(i) && how == Spoil::kBlank) {
        f.left_grey = cv::Mat(f.left_grey.size(), CV_8UC1, cv::Scalar(128));
        f.right_grey = f.left_grey.clone();
      } else if (spoilt(i)) {
        // A fast head turn's blur: 60 px horizontal smear (~0.17 rad in 1/60 s exposure at f = 350 px).
        const cv::Mat kernel = cv::Mat::ones(1, 61, CV_32F) / 61.0;
        cv::filter2D(f.left_grey, f.left_grey, -1, kernel);
        cv::filter2D(f.right_grey, f.right_grey, -1, kernel);
      }
      const TimestampNs from = i == 0 ? f.t - 1'000'000'000 : rec_->frame(i - 1).t;
      const std::vector<recording::ImuSample> imu = imu_between(from, f.t);
      auto est = stage.process({&f, &imu});
      EXPECT_TRUE(est.ok()) << est.error().message;
      if (!est.ok()) return r;
      r.estimates.push_back(*est);
      trajectory.add(est->t, est->T_curr_prev);
    }
    auto m = eval::compare_trajectories(trajectory.poses(), eval::to_timed_poses(rec_->gt_poses()));
    EXPECT_TRUE(m.ok());
    if (m.ok()) r.metrics = *m;
    r.gyro_bias = stage.gyro_bias();
    return r;
  }

  static double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
  }

  static const recording::RecordingReader* rec_;
};
const recording::RecordingReader* SimWalk::rec_ = nullptr;

/// Two frames are enough for the tests of the interface.
class SimPair : public SimWalk {
 protected:
  static void SetUpTestSuite() { rec_ = walk(2); }
};

// The target is 5 cm over 30 frames (2 s, ~2.6 m) at 1280x720; over 10 frames at half the
// resolution, a third of the time and twice the pixel size, the same 5 cm with margin must hold
// and a tenth of it is what a working estimator reaches.
constexpr double kMaxPositionErrorM = 0.02;
constexpr double kMaxRotationErrorDeg = 0.5;

TEST_F(SimPair, FirstFrameIsTheIdentityWithoutSource) {
  EgomotionStage stage(EgomotionConfig{}, rec_->calibration().T_imu_cam0, 15.0);
  EXPECT_EQ(stage.name(), "egomotion");
  const RectifiedFrame f = frame(0);
  const auto imu = imu_between(f.t - 1'000'000'000, f.t);
  auto est = stage.process({&f, &imu});
  ASSERT_TRUE(est.ok()) << est.error().message;
  EXPECT_EQ(est->source, MotionSource::kNone);
  EXPECT_EQ(est->confidence, 0.0);
  EXPECT_TRUE(est->T_curr_prev.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(est->t, f.t);
  EXPECT_GT(est->features, 50);  // detected for the next frame
}

TEST_F(SimWalk, TracksTheExactMotionWithTheGyro) {
  const Run r = run(true, [](std::size_t) { return false; });
  ASSERT_EQ(r.estimates.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 1; i < r.estimates.size(); ++i) {
    EXPECT_EQ(r.estimates[i].source, MotionSource::kVisionImu) << "frame " << i;
    EXPECT_GT(r.estimates[i].confidence, 0.5) << "frame " << i;
    EXPECT_GE(r.estimates[i].inliers, 50) << "frame " << i;
  }
  EXPECT_EQ(r.metrics.matched_frames, kFrames);
  EXPECT_LT(r.metrics.max_position_error_m, kMaxPositionErrorM);
  EXPECT_LT(r.metrics.max_rotation_error_deg, kMaxRotationErrorDeg);

  // The gyro bias is learnt from vision: nine updates at a gain of 0.1 close 61 % of the gap,
  // vision's rotation noise blurs the rest.
  const Eigen::Vector3d truth = sim::ImuModel::for_seed(3).gyro_bias;
  EXPECT_LT((r.gyro_bias - truth).norm(), 0.6 * truth.norm())
      << "estimate " << r.gyro_bias.transpose() << " truth " << truth.transpose();
}

TEST_F(SimWalk, TracksTheExactMotionWithoutAnImu) {
  const Run r = run(false, [](std::size_t) { return false; });
  ASSERT_EQ(r.estimates.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 1; i < r.estimates.size(); ++i)
    EXPECT_EQ(r.estimates[i].source, MotionSource::kVision) << "frame " << i;
  EXPECT_LT(r.metrics.max_position_error_m, kMaxPositionErrorM);
  EXPECT_LT(r.metrics.max_rotation_error_deg, kMaxRotationErrorDeg);
}

class SimWalkSpoilt : public SimWalk, public ::testing::WithParamInterface<Spoil> {};

TEST_P(SimWalkSpoilt, GyroCarriesTheRotationThroughSpoiltFramesThenVisionRecovers) {
  auto spoilt = [](std::size_t i) { return i >= 4 && i <= 6; };
  const Run r = run(true, spoilt, GetParam());
  ASSERT_EQ(r.estimates.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 4; i <= 6; ++i) {
    const MotionEstimate& e = r.estimates[i];
    EXPECT_EQ(e.source, MotionSource::kImu) << "frame " << i;
    EXPECT_LE(e.confidence, 0.2) << "frame " << i;
    EXPECT_GT(e.confidence, 0.0) << "frame " << i;
    // Gyro noise and an unestimated bias of up to 5e-3 rad/s give ~0.02 deg a frame.
    EXPECT_LT(rotation_error_deg(e.T_curr_prev, gt_motion(i)), 0.1) << "frame " << i;
  }
  // The first frame after the blank measures against the last good one: vision again, and the
  // fallback's translation guesses are corrected, so the trajectory is as good as without blanks.
  // It tracks across four frames' motion, so it keeps fewer features: above any gyro-only
  // estimate, full confidence again from the next frame on.
  EXPECT_EQ(r.estimates[7].source, MotionSource::kVisionImu);
  EXPECT_GT(r.estimates[7].confidence, EgomotionConfig{}.fallback_confidence);
  for (std::size_t i = 8; i < r.estimates.size(); ++i) {
    EXPECT_EQ(r.estimates[i].source, MotionSource::kVisionImu) << "frame " << i;
    EXPECT_GT(r.estimates[i].confidence, 0.5) << "frame " << i;
  }
  EXPECT_LT(r.metrics.end_error_m, kMaxPositionErrorM);
}

INSTANTIATE_TEST_SUITE_P(BlankAndBlur, SimWalkSpoilt, ::testing::Values(Spoil::kBlank, Spoil::kMotionBlur));

TEST_F(SimWalk, WithoutAnImuBlankedFramesHaveNoEstimate) {
  const Run r = run(false, [](std::size_t i) { return i == 5; });
  ASSERT_EQ(r.estimates.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(r.estimates[5].source, MotionSource::kNone);
  EXPECT_EQ(r.estimates[5].confidence, 0.0);
  EXPECT_EQ(r.estimates[6].source, MotionSource::kVision);
  EXPECT_LT(r.metrics.end_error_m, kMaxPositionErrorM);
}

TEST_F(SimPair, BadInputIsAnError) {
  EgomotionStage stage(EgomotionConfig{}, std::nullopt, 15.0);
  EXPECT_EQ(stage.process({nullptr, nullptr}).error().code, ErrorCode::kInvalidInput);

  RectifiedFrame empty = frame(0);
  empty.left_grey = cv::Mat();
  EXPECT_EQ(stage.process({&empty, nullptr}).error().code, ErrorCode::kInvalidInput);

  RectifiedFrame colour = frame(0);
  cv::cvtColor(colour.left_grey, colour.left_grey, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(stage.process({&colour, nullptr}).error().code, ErrorCode::kInvalidInput);

  RectifiedFrame sizes = frame(0);
  sizes.right_grey = sizes.right_grey(cv::Rect(0, 0, 320, 180)).clone();
  EXPECT_EQ(stage.process({&sizes, nullptr}).error().code, ErrorCode::kInvalidInput);

  RectifiedFrame geometry = frame(0);
  geometry.geometry.baseline_m = 0;
  EXPECT_EQ(stage.process({&geometry, nullptr}).error().code, ErrorCode::kInvalidInput);

  const RectifiedFrame f0 = frame(0);
  ASSERT_TRUE(stage.process({&f0, nullptr}).ok());
  auto again = stage.process({&f0, nullptr});  // same timestamp
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("timestamps"), std::string::npos);

  EgomotionConfig bad;
  bad.min_inliers = 2;
  EXPECT_FALSE(validate_config(bad).ok());
  EgomotionStage bad_stage(bad, std::nullopt, 15.0);
  EXPECT_EQ(bad_stage.process({&f0, nullptr}).error().code, ErrorCode::kInvalidInput);
}

TEST_F(SimPair, ResetStartsOver) {
  EgomotionStage stage(EgomotionConfig{}, std::nullopt, 15.0);
  const RectifiedFrame f0 = frame(0), f1 = frame(1);
  ASSERT_TRUE(stage.process({&f0, nullptr}).ok());
  ASSERT_TRUE(stage.process({&f1, nullptr}).ok());
  stage.reset();
  auto est = stage.process({&f0, nullptr});  // an earlier timestamp is a first frame again
  ASSERT_TRUE(est.ok()) << est.error().message;
  EXPECT_EQ(est->source, MotionSource::kNone);

  // Another image size (a camera mode change) starts over too.
  RectifiedFrame small = frame(1);
  cv::resize(small.left_grey, small.left_grey, cv::Size(320, 180));
  cv::resize(small.right_grey, small.right_grey, cv::Size(320, 180));
  small.geometry = {small.geometry.f_px / 2, 160, 90, small.geometry.baseline_m, cv::Size(320, 180)};
  est = stage.process({&small, nullptr});
  ASSERT_TRUE(est.ok()) << est.error().message;
  EXPECT_EQ(est->source, MotionSource::kNone);
}

// KITTI odometry 06, frames 0-50 (car, 10 Hz, ~60 m): end-point drift within 1.0 % of the
// distance (libviso2: 1.07 %), vision only.
TEST(EgomotionKitti, OdometryClipDriftsAtMostOnePercent) {
  const auto src = test::shared_data_dir() / "sequence_kitti_odometry_06";
  if (!std::filesystem::exists(src / "poses.txt")) GTEST_SKIP() << "no KITTI odometry clip under " << src;
  test::TempDir dir;
  const auto rec_dir = dir.path() / "kitti";
  ASSERT_TRUE(datasets::import_dataset({datasets::Kind::kKittiOdometry, src, "", rec_dir, -1}).ok());
  auto rec = recording::RecordingReader::open(rec_dir);
  ASSERT_TRUE(rec.ok()) << rec.error().message;
  ASSERT_FALSE(rec->calibration().T_imu_cam0.has_value());
  const recording::StereoCalibration& c = rec->calibration();
  ASSERT_TRUE(c.rectified);
  EgomotionStage stage(EgomotionConfig{}, std::nullopt, 15.0);
  eval::TrajectoryAccumulator trajectory;
  for (std::size_t i = 0; i < rec->frame_count(); ++i) {
    auto images = rec->load_frame(i);
    ASSERT_TRUE(images.ok());
    RectifiedFrame f;
    f.t = images->t;
    f.index = static_cast<std::int64_t>(i);
    f.left = images->left;
    f.left_grey = images->left;
    f.right_grey = images->right;
    f.geometry = {c.K0(0, 0), c.K0(0, 2), c.K0(1, 2), c.baseline_m(), c.image_size()};
    auto est = stage.process({&f, nullptr});
    ASSERT_TRUE(est.ok()) << est.error().message;
    if (i > 0) {
      EXPECT_EQ(est->source, MotionSource::kVision) << "frame " << i;
    }
    trajectory.add(est->t, est->T_curr_prev);
  }
  auto m = eval::compare_trajectories(trajectory.poses(), eval::to_timed_poses(rec->gt_poses()));
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->matched_frames, 51);
  EXPECT_GT(m->path_length_m, 50.0);
  EXPECT_LE(m->end_drift_percent, 1.0);
}

}  // namespace
}  // namespace sov::egomotion

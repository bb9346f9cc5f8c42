// Trajectory metrics (hil/eval) and sov-eval-trajectory.

#include <cmath>

#include <gtest/gtest.h>

#include "sov/eval/trajectory_metrics.h"
#include "test_support.h"

namespace sov::eval {
namespace {

/// A straight walk along the camera's z at 1 m a frame, frames 0.1 s apart, world = first frame.
std::vector<TimedPose> straight(int n, double scale = 1.0, double yaw_rad_per_frame = 0.0) {
  std::vector<TimedPose> out;
  for (int i = 0; i < n; ++i) {
    TimedPose p;
    p.t = 1'000'000'000LL + i * 100'000'000LL;
    p.T_world_cam0.translation() = Eigen::Vector3d(0, 0, i * scale);
    p.T_world_cam0.linear() =
        Eigen::AngleAxisd(i * yaw_rad_per_frame, Eigen::Vector3d::UnitY()).toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

TEST(TrajectoryMetrics, ScaleErrorIsTheDrift) {
  auto m = compare_trajectories(straight(11, 1.01), straight(11));
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->matched_frames, 11);
  EXPECT_NEAR(m->path_length_m, 10.0, 1e-9);
  EXPECT_NEAR(m->end_error_m, 0.1, 1e-9);
  EXPECT_NEAR(m->end_drift_percent, 1.0, 1e-7);
  EXPECT_NEAR(m->max_position_error_m, 0.1, 1e-9);
  // errors 0.01 i for i = 0..10: rms = 0.01 sqrt(385 / 11)
  EXPECT_NEAR(m->rms_position_error_m, 0.01 * std::sqrt(385.0 / 11.0), 1e-9);
  EXPECT_NEAR(m->max_rotation_error_deg, 0.0, 1e-9);
}

TEST(TrajectoryMetrics, BothAreTakenRelativeToTheirFirstFrame) {
  auto gt = straight(5);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(3, -2, 1);
  for (auto& p : gt) p.T_world_cam0 = offset * p.T_world_cam0;  // another world frame, same motion
  auto m = compare_trajectories(straight(5), gt);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->max_position_error_m, 0.0, 1e-9);
  EXPECT_NEAR(m->max_rotation_error_deg, 0.0, 1e-6);
}

TEST(TrajectoryMetrics, RotationErrorInDegrees) {
  auto m = compare_trajectories(straight(3, 1.0, 0.01), straight(3));
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->end_rotation_error_deg, 0.02 * 180.0 / M_PI, 1e-9);
}

TEST(TrajectoryMetrics, FramesAreMatchedByTimestamp) {
  auto est = straight(10);
  est.erase(est.begin() + 3, est.begin() + 6);  // frames 3-5 missing from the estimate
  auto m = compare_trajectories(est, straight(10));
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->matched_frames, 7);
  EXPECT_FALSE(compare_trajectories(straight(1), straight(10)).ok());
}

TEST(TrajectoryMetrics, AccumulatorChainsFrameToFrameMotion) {
  TrajectoryAccumulator acc;
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  T_curr_prev.translation() = Eigen::Vector3d(0, 0, -1);  // the camera moves 1 m forward
  acc.add(10, Eigen::Isometry3d::Identity());
  acc.add(20, T_curr_prev);
  acc.add(30, T_curr_prev);
  ASSERT_EQ(acc.poses().size(), 3u);
  EXPECT_TRUE(acc.poses()[0].T_world_cam0.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(acc.poses()[2].T_world_cam0.translation().isApprox(Eigen::Vector3d(0, 0, 2)));
}

TEST(TrajectoryMetrics, TumRoundTripKeepsNanoseconds) {
  test::TempDir dir;
  auto poses = straight(4, 1.0, 0.05);
  poses[1].t = 1'234'567'891'234'567'891LL;
  poses[2].t = poses[1].t + 1;
  poses[3].t = poses[2].t + 1;
  poses[0].t = 5;
  ASSERT_TRUE(write_tum_trajectory(dir / "t.tum", poses).ok());
  auto back = read_tum_trajectory(dir / "t.tum");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ((*back)[i].t, poses[i].t);
    EXPECT_TRUE((*back)[i].T_world_cam0.isApprox(poses[i].T_world_cam0, 1e-8));
  }
}

TEST(TrajectoryMetrics, BadTumLinesNameTheLine) {
  test::TempDir dir;
  test::write_text(dir / "a.tum", "# comment\n1.0 0 0 0 0 0 0 1\n2.0 0 0 x 0 0 0 1\n");
  auto a = read_tum_trajectory(dir / "a.tum");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("a.tum:3"), std::string::npos) << a.error().message;
  test::write_text(dir / "b.tum", "1.0 0 0 0 0 0 0 2\n");
  EXPECT_NE(read_tum_trajectory(dir / "b.tum").error().message.find("unit"), std::string::npos);
  test::write_text(dir / "c.tum", "2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  EXPECT_NE(read_tum_trajectory(dir / "c.tum").error().message.find("increase"), std::string::npos);
  EXPECT_EQ(read_tum_trajectory(dir / "missing.tum").error().code, ErrorCode::kNotFound);
  test::write_text(dir / "d.tum", "1e0 0 0 0 0 0 0 1\n2.5 0 0 0 0 0 0 1\n");  // other writers' forms
  auto d = read_tum_trajectory(dir / "d.tum");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ((*d)[0].t, 1'000'000'000);
  EXPECT_EQ((*d)[1].t, 2'500'000'000);
}

TEST(SovEvalTrajectory, PrintsTheMetricsAndRejectsBadInput) {
  test::TempDir dir;
  const auto rec = dir.path() / "rec";
  test::write_small_recording(rec, 3);
  // gt/poses.csv for the small recording: standing still, then 0.1 m forward a frame.
  {
    auto reader = recording::RecordingReader::open(rec);
    ASSERT_TRUE(reader.ok());
  }
  std::filesystem::create_directories(rec / "gt");
  test::write_text(rec / "gt" / "poses.csv",
                   "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z\n"
                   "1000000000,0,0,0,1,0,0,0\n1066666667,0,0,0.1,1,0,0,0\n1133333334,0,0,0.2,1,0,0,0\n");
  test::write_text(dir / "t.tum",
                   "1.000000000 0 0 0 0 0 0 1\n1.066666667 0 0 0.1 0 0 0 1\n1.133333334 0 0 0.21 0 0 0 1\n");
  const std::string bin = (test::bin_dir() / "sov-eval-trajectory").string();
  auto ok = test::run_command(
      bin + " --trajectory " + (dir / "t.tum").string() + " --recording " + rec.string(), dir.path());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("matched_frames 3"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("end_drift_percent 5"), std::string::npos) << ok.out;  // 0.01 m of 0.2 m

  test::write_text(dir / "bad.tum", "1.0 0 0\n");
  auto bad = test::run_command(
      bin + " --trajectory " + (dir / "bad.tum").string() + " --recording " + rec.string(), dir.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.tum:1"), std::string::npos) << bad.err;
  auto missing = test::run_command(bin + " --trajectory " + (dir / "t.tum").string(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
}

}  // namespace
}  // namespace sov::eval

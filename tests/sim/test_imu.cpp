// The IMU and the trajectory: analytic derivatives, gyro integration against the GT poses of a
// recording, accelerometer magnitude, timestamps.

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sim_test_util.h"
#include "sov/recording/recording.h"
#include "sov/sim/imu.h"
#include "sov/sim/trajectory.h"

namespace sov::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d log_so3(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(SimTrajectory, DerivativesAreExact) {
  const HeadTrajectory h = HeadTrajectory::for_seed(9);
  const double dt = 1e-4;
  for (double t : {0.0, 0.37, 1.9, 5.25}) {
    const HeadState s = h.at(t), a = h.at(t - dt), b = h.at(t + dt);
    // Central differences have error ~dt^2/6 * third derivative: <1e-6 for 2 Hz motion of cm size.
    EXPECT_LT(((b.p_world_cam - a.p_world_cam) / (2 * dt) - s.v_world).norm(), 1e-6);
    EXPECT_LT(((b.v_world - a.v_world) / (2 * dt) - s.a_world).norm(), 1e-5);
    const Vector3d omega = log_so3(b.R_world_cam * a.R_world_cam.transpose()) / (2 * dt);
    EXPECT_LT((omega - s.omega_world).norm(), 1e-6);
    EXPECT_LT(((b.omega_world - a.omega_world) / (2 * dt) - s.alpha_world).norm(), 1e-5);
  }
  // The motion described in the header: walking 1.2-1.4 m/s, head 1.55-1.65 m, looking down.
  EXPECT_GE(h.speed_mps(), 1.2);
  EXPECT_LE(h.speed_mps(), 1.4);
  const HeadState s = h.at(0);
  EXPECT_NEAR(s.p_world_cam.z(), 1.6, 0.07);
  const double pitch_down = std::asin(-s.R_world_cam.col(2).z()) * 180 / M_PI;
  EXPECT_GT(pitch_down, 6);
  EXPECT_LT(pitch_down, 19);
}

TEST(SimImu, GyroIntegratesToRelativeRotationOfGtPoses) {
  test::TempDir dir("imu");
  const SimOptions o = test::small_options("street", 21, 12, dir.path() / "rec", 64, 36);
  ASSERT_TRUE(write_recording(o));
  auto rec = recording::RecordingReader::open(o.out);
  ASSERT_TRUE(rec) << rec.error().message;
  ASSERT_TRUE(rec->calibration().T_imu_cam0.has_value());
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) T(i, j) = (*rec->calibration().T_imu_cam0)(i, j);
  }
  const Matrix3d R_cam_imu = T.topLeftCorner<3, 3>().transpose();
  const auto& imu = rec->imu();
  const auto& poses = rec->gt_poses();
  ASSERT_EQ(poses.size(), 12u);
  ASSERT_LE(imu.front().t, poses.front().t);
  ASSERT_GE(imu.back().t, poses.back().t);
  for (std::size_t i = 1; i < imu.size(); ++i) ASSERT_EQ(imu[i].t - imu[i - 1].t, 5'000'000);
  const ImuModel model = ImuModel::for_seed(o.seed);
  auto gyro_at = [&](TimestampNs t) {  // linear interpolation between samples, bias removed
    std::size_t j = 0;
    while (j + 2 < imu.size() && imu[j + 1].t <= t) ++j;
    const double a = static_cast<double>(t - imu[j].t) / static_cast<double>(imu[j + 1].t - imu[j].t);
    Vector3d w;
    for (int k = 0; k < 3; ++k) w[k] = (1 - a) * imu[j].gyro[k] + a * imu[j + 1].gyro[k];
    return Vector3d(w - model.gyro_bias);
  };
  auto R_world_imu = [&](std::size_t k) {
    const auto& q = poses[k].q_wxyz;
    return Matrix3d(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix() * R_cam_imu);
  };
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    Matrix3d R = Matrix3d::Identity();
    const TimestampNs ta = poses[k].t, tb = poses[k + 1].t;
    const int steps = 200;  // midpoint rule on 0.33 ms steps: discretisation error ~1e-8 rad
    for (int s = 0; s < steps; ++s) {
      const TimestampNs t0 = ta + (tb - ta) * s / steps, t1 = ta + (tb - ta) * (s + 1) / steps;
      const Vector3d w = gyro_at((t0 + t1) / 2);
      const Vector3d phi = w * static_cast<double>(t1 - t0) * 1e-9;
      R = R * Eigen::AngleAxisd(phi.norm(), phi.norm() > 0 ? Vector3d(phi.normalized()) : Vector3d::UnitX())
                  .toRotationMatrix();
    }
    const Matrix3d R_gt = R_world_imu(k).transpose() * R_world_imu(k + 1);
    // The white noise integrates to sigma * dt_sample * sqrt(n) = 1.7e-3 * 5e-3 * sqrt(13) = 3e-5 rad
    // per axis over a frame; interpolating 200 Hz samples of 2 Hz motion costs < 1e-5 rad. 2e-4 rad
    // is over 5 sigma; a sign, axis or frame error is ~1e-2 rad (the head turns ~0.3 rad/s).
    EXPECT_LT(log_so3(R.transpose() * R_gt).norm(), 2e-4) << "frames " << k << "-" << k + 1;
    EXPECT_GT(log_so3(R_gt).norm(), 1e-3);  // the head really turned
  }
}

TEST(SimImu, AccelerometerAveragesToGravity) {
  const HeadTrajectory h = HeadTrajectory::for_seed(4);
  const ImuModel m = ImuModel::for_seed(4);
  const auto samples = synthesize_imu(h, m, 0, 10'000'000'000LL, 0, 4);  // 10 s
  ASSERT_EQ(samples.size(), 2001u);
  Vector3d mean = Vector3d::Zero();
  for (const auto& s : samples) mean += Vector3d(s.accel[0], s.accel[1], s.accel[2]) - m.accel_bias;
  mean /= static_cast<double>(samples.size());
  // Over 20 steps the bob (2.4 m/s^2 peak) averages to < 0.02 m/s^2 and the 1-2 deg head tilt
  // changes the projection of g by < 1e-3 of it: the mean specific force is g to 0.05 m/s^2. It
  // points along the IMU's +z (up) tilted by the 10-15 deg camera pitch: z > cos(15 deg) g.
  EXPECT_NEAR(mean.norm(), kGravity, 0.05);
  EXPECT_GT(mean.z(), 0.9 * kGravity);
  // At one instant, noise-free: the exact model.
  const recording::ImuSample ideal = ideal_imu_sample(h, m, 0.5);
  const double norm = cv::norm(ideal.accel);
  EXPECT_GT(norm, kGravity - 3);
  EXPECT_LT(norm, kGravity + 3);
}

}  // namespace
}  // namespace sov::sim

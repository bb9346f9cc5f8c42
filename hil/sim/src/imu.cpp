#include "sov/sim/imu.h"

#include <cmath>

#include "rng.h"

namespace sov::sim {
namespace {

cv::Vec3d to_cv(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

Eigen::Isometry3d ImuModel::default_T_imu_cam0() {
  // IMU body axes: x forward (= cam z), y left (= -cam x), z up (= -cam y).
  Eigen::Matrix3d R_imu_cam;
  R_imu_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Vector3d p_cam_imu(0.075, -0.02, -0.03);  // IMU origin in cam0: right, up, behind
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_imu_cam;
  T.translation() = -R_imu_cam * p_cam_imu;
  return T;
}

ImuModel ImuModel::for_seed(std::uint64_t seed) {
  ImuModel m;
  m.T_imu_cam0 = default_T_imu_cam0();
  Rng r(seed ^ 0x696d7562696173ULL);
  for (int k = 0; k < 3; ++k) m.gyro_bias[k] = r.uniform(-5e-3, 5e-3);
  for (int k = 0; k < 3; ++k) m.accel_bias[k] = r.uniform(-5e-2, 5e-2);
  return m;
}

recording::ImuSample ideal_imu_sample(const HeadTrajectory& trajectory, const ImuModel& model, double t_s) {
  const HeadState s = trajectory.at(t_s);
  const Eigen::Isometry3d T_cam_imu = model.T_imu_cam0.inverse();
  const Eigen::Matrix3d R_imu_cam = model.T_imu_cam0.linear();
  const Eigen::Matrix3d R_world_imu = s.R_world_cam * T_cam_imu.linear();
  // Lever arm from cam0 to the IMU, world frame; rigid-body acceleration of the IMU point.
  const Eigen::Vector3d r = s.R_world_cam * T_cam_imu.translation();
  const Eigen::Vector3d a_imu =
      s.a_world + s.alpha_world.cross(r) + s.omega_world.cross(s.omega_world.cross(r));
  const Eigen::Vector3d g_world(0, 0, -kGravity);
  recording::ImuSample out;
  out.gyro = to_cv(R_imu_cam * (s.R_world_cam.transpose() * s.omega_world));
  out.accel = to_cv(R_world_imu.transpose() * (a_imu - g_world));
  return out;
}

std::vector<recording::ImuSample> synthesize_imu(const HeadTrajectory& trajectory, const ImuModel& model,
                                                 TimestampNs t_begin, TimestampNs t_end, TimestampNs t_origin,
                                                 std::uint64_t noise_seed) {
  std::vector<recording::ImuSample> out;
  const auto period = static_cast<TimestampNs>(std::llround(1e9 / model.rate_hz));
  Rng r(noise_seed ^ 0x696d756e6f697365ULL);
  for (TimestampNs t = t_begin; t <= t_end; t += period) {
    recording::ImuSample s = ideal_imu_sample(trajectory, model, static_cast<double>(t - t_origin) * 1e-9);
    s.t = t;
    for (int k = 0; k < 3; ++k) s.gyro[k] += model.gyro_bias[k] + model.gyro_sigma * r.gaussian();
    for (int k = 0; k < 3; ++k) s.accel[k] += model.accel_bias[k] + model.accel_sigma * r.gaussian();
    out.push_back(s);
  }
  return out;
}

}  // namespace sov::sim

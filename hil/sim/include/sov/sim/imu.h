#pragma once
// \brief IMU synthesis from the analytic head trajectory: gyro and accelerometer in the IMU's own
// frame (x forward, y left, z up), with white noise and a constant per-seed bias.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/time.h"
#include "sov/recording/recording.h"
#include "sov/sim/trajectory.h"

namespace sov::sim {

inline constexpr double kGravity = 9.81;  ///< m/s^2, g_world = (0, 0, -kGravity)

/// \brief IMU mounting, noise and bias. Noise: gyro 1.7e-3 rad/s and accelerometer 2.8e-2 m/s^2
/// standard deviation per sample at 200 Hz (densities 1.2e-4 rad/s/sqrt(Hz), 2.0e-3 m/s^2/sqrt(Hz));
/// bias per axis uniform in +-5e-3 rad/s and +-5e-2 m/s^2, constant, drawn from the seed.
struct ImuModel {
  Eigen::Isometry3d T_imu_cam0 = Eigen::Isometry3d::Identity();  ///< X_imu = T_imu_cam0 * X_cam0
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  double gyro_sigma = 1.7e-3;
  double accel_sigma = 2.8e-2;
  double rate_hz = 200;

  /// The IMU sits 7.5 cm right of cam0 (between the cameras), 2 cm above and 3 cm behind it.
  static Eigen::Isometry3d default_T_imu_cam0();
  static ImuModel for_seed(std::uint64_t seed);
};

/// \brief The exact (noise- and bias-free) gyro and accelerometer of the IMU at time t_s.
recording::ImuSample ideal_imu_sample(const HeadTrajectory& trajectory, const ImuModel& model, double t_s);

/// \brief Samples at rate_hz from t_begin to t_end (inclusive where on the grid); t_origin is the
/// timestamp of trajectory time 0. Noise and bias included; deterministic in noise_seed.
std::vector<recording::ImuSample> synthesize_imu(const HeadTrajectory& trajectory, const ImuModel& model,
                                                 TimestampNs t_begin, TimestampNs t_end, TimestampNs t_origin,
                                                 std::uint64_t noise_seed);

}  // namespace sov::sim

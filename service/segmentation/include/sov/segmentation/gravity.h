#pragma once
// \brief The direction of gravity in the IMU frame, from the gyro and accelerometer: a
// complementary filter. The gyro carries the direction through fast head motion; the
// accelerometer, averaged over the filter's time constant, removes the gyro's drift and the
// walking's accelerations (a head bobbing 1.5 cm at 2 Hz accelerates ~2.4 m/s^2).

#include <optional>

#include <Eigen/Core>

#include "sov/common/time.h"
#include "sov/recording/recording.h"

namespace sov::segmentation {

class GravityEstimator {
 public:
  explicit GravityEstimator(double time_constant_s = 1.0) : tau_s_(time_constant_s) {}

  /// Feeds one sample (time order); a sample more than 0.5 s after the last restarts the filter.
  void add(const recording::ImuSample& s);
  /// Unit vector along gravity (pointing down) in the IMU frame; nullopt before the first sample.
  std::optional<Eigen::Vector3d> down_imu() const;
  /// Seconds of samples since the filter (re)started.
  double settled_s() const { return settled_s_; }

 private:
  double tau_s_;
  Eigen::Vector3d down_ = Eigen::Vector3d::Zero();
  TimestampNs last_t_ = 0;
  bool started_ = false;
  double settled_s_ = 0;
};

}  // namespace sov::segmentation

#include "sov/segmentation/gravity.h"

#include <cmath>

#include <Eigen/Geometry>

namespace sov::segmentation {

void GravityEstimator::add(const recording::ImuSample& s) {
  const Eigen::Vector3d f(s.accel[0], s.accel[1], s.accel[2]);  // specific force: up at rest
  const double fn = f.norm();
  if (!std::isfinite(fn)) return;
  const double dt = started_ ? static_cast<double>(s.t - last_t_) * 1e-9 : 0.0;
  if (!started_ || dt < 0 || dt > 0.5) {
    if (fn < 1.0) return;  // free fall or a broken sample: no direction to start from
    down_ = -f / fn;
    started_ = true;
    settled_s_ = 0;
    last_t_ = s.t;
    return;
  }
  last_t_ = s.t;
  settled_s_ += dt;
  // Gravity is fixed in the world, so in the body it turns against the body's rotation.
  const Eigen::Vector3d w(s.gyro[0], s.gyro[1], s.gyro[2]);
  const double angle = w.norm() * dt;
  if (angle > 0) down_ = Eigen::AngleAxisd(-angle, w.normalized()) * down_;
  // The accelerometer pulls towards its direction with weight dt / tau, where it reads near 1 g.
  if (fn > 0.5 * 9.81 && fn < 1.5 * 9.81) {
    const double k = std::min(1.0, dt / tau_s_);
    down_ = (1.0 - k) * down_ + k * (-f / fn);
  }
  down_.normalize();
}

std::optional<Eigen::Vector3d> GravityEstimator::down_imu() const {
  if (!started_) return std::nullopt;
  return down_;
}

}  // namespace sov::segmentation

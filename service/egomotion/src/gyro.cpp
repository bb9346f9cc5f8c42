#include "gyro.h"

#include <algorithm>

namespace sov::egomotion::detail {

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

namespace {
Eigen::Vector3d rate(const recording::ImuSample& s) {
  return {s.gyro[0], s.gyro[1], s.gyro[2]};
}
}  // namespace

std::optional<Eigen::Matrix3d> integrate_gyro(const std::optional<recording::ImuSample>& before,
                                              const std::vector<recording::ImuSample>& samples,
                                              TimestampNs t_prev, TimestampNs t_curr,
                                              const Eigen::Vector3d& bias, TimestampNs max_gap_ns) {
  if (samples.empty() || t_curr <= t_prev) return std::nullopt;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  TimestampNs t = t_prev;
  // The rate at t_prev: interpolated between the sample before and the first one when known.
  Eigen::Vector3d w_prev = rate(samples.front());
  if (before && before->t < samples.front().t && before->t <= t_prev) {
    const double a =
        static_cast<double>(t_prev - before->t) / static_cast<double>(samples.front().t - before->t);
    w_prev = (1.0 - a) * rate(*before) + a * rate(samples.front());
  }
  for (const recording::ImuSample& s : samples) {
    if (s.t <= t) continue;  // out of order or duplicate: skip, the interval is covered
    const TimestampNs te = std::min(s.t, t_curr);
    if (te - t > max_gap_ns) return std::nullopt;
    const Eigen::Vector3d w = 0.5 * (w_prev + rate(s)) - bias;
    R = R * so3_exp(w * (static_cast<double>(te - t) * 1e-9));
    t = te;
    w_prev = rate(s);
  }
  if (t_curr > t) {
    if (t_curr - t > max_gap_ns) return std::nullopt;
    R = R * so3_exp((w_prev - bias) * (static_cast<double>(t_curr - t) * 1e-9));
  }
  return R;
}

}  // namespace sov::egomotion::detail

#include "motion_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "gyro.h"

namespace sov::egomotion::detail {

namespace {

constexpr double kMinDepthM = 1e-3;  // points nearer than this (or behind) cannot be projected

/// Residual (predicted - observed) and, when J is given, its Jacobian w.r.t. the left-multiplied
/// pose increment (rotation vector, translation). false behind the camera.
bool residual(const Eigen::Vector3d& X_ref, const StereoObservation& o, const StereoCamera& cam,
              const Eigen::Isometry3d& T, Eigen::Vector3d& r, Eigen::Matrix<double, 3, 6>* J) {
  const Eigen::Vector3d p = T * X_ref;  // p_curr
  if (p.z() < kMinDepthM) return false;
  const double iz = 1.0 / p.z();
  r << cam.f * p.x() * iz + cam.cx - o.ul, cam.f * p.y() * iz + cam.cy - o.vl,
      cam.f * (p.x() - cam.b) * iz + cam.cx - o.ur;
  if (J) {
    Eigen::Matrix3d Jp;  // d(ul, vl, ur) / d p_curr
    Jp << cam.f * iz, 0, -cam.f * p.x() * iz * iz, 0, cam.f * iz, -cam.f * p.y() * iz * iz, cam.f * iz, 0,
        -cam.f * (p.x() - cam.b) * iz * iz;
    Eigen::Matrix3d skew;  // d p / d w = -[p]x
    skew << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
    J->leftCols<3>() = Jp * skew;
    J->rightCols<3>() = Jp;
  }
  return true;
}

/// T after the left-multiplied increment (rotation vector, translation).
Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Matrix3d dR = so3_exp(delta.head<3>());
  Eigen::Isometry3d next = Eigen::Isometry3d::Identity();
  next.linear() = dR * T.linear();
  next.translation() = dR * T.translation() + delta.tail<3>();
  return next;
}

/// Many small updates let rounding creep into the rotation: project it back.
Eigen::Isometry3d orthonormalized(Eigen::Isometry3d T) {
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

}  // namespace

double center_weight(const StereoObservation& o, const StereoCamera& cam, double offset) {
  if (offset <= 0) return 1.0;
  return 1.0 / (std::abs(o.ul - cam.cx) / cam.cx + offset);
}

double reprojection_error2(const Eigen::Vector3d& X_ref, const StereoObservation& obs,
                           const StereoCamera& cam, const Eigen::Isometry3d& T_curr_ref) {
  Eigen::Vector3d r;
  if (!residual(X_ref, obs, cam, T_curr_ref, r, nullptr)) return std::numeric_limits<double>::max();
  return r.squaredNorm();
}

Eigen::Isometry3d refine_motion(const std::vector<Eigen::Vector3d>& X_ref,
                                const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                                const std::vector<int>& indices, Eigen::Isometry3d T, int iterations,
                                double huber_px, const Eigen::Matrix3d* R_prior, double prior_rad_per_px,
                                double center_weight_offset) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Vector3d r;
    Eigen::Matrix<double, 3, 6> J;
    int used = 0;
    for (int i : indices) {
      if (!residual(X_ref[static_cast<std::size_t>(i)], obs[static_cast<std::size_t>(i)], cam, T, r, &J))
        continue;
      const double n = r.norm();
      const double w = center_weight(obs[static_cast<std::size_t>(i)], cam, center_weight_offset) *
                       (n <= huber_px ? 1.0 : huber_px / n);
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * r;
      ++used;
    }
    if (R_prior) {
      const double s = 1.0 / prior_rad_per_px;
      const Eigen::Vector3d rp = so3_log(T.linear() * R_prior->transpose()) * s;
      // d log(exp(w) E) / d w ~ I for the small E a prior sees.
      H.topLeftCorner<3, 3>() += s * s * Eigen::Matrix3d::Identity();
      g.head<3>() += s * rp;
    }
    if (used < 3 && !R_prior) break;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) break;
    T = apply_increment(T, delta);
    if (delta.squaredNorm() < 1e-16) break;
  }
  return orthonormalized(T);
}

Eigen::Isometry3d refine_two_view(std::vector<Eigen::Vector3d>& X_ref,
                                  const std::vector<StereoObservation>& ref_obs,
                                  const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                                  const std::vector<int>& indices, Eigen::Isometry3d T, int iterations,
                                  double huber_px, const Eigen::Matrix3d* R_prior, double prior_rad_per_px,
                                  double center_weight_offset) {
  using Mat63 = Eigen::Matrix<double, 6, 3>;
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Matrix3d> Hxx_inv(indices.size());
  std::vector<Mat63> Hpx(indices.size());
  std::vector<Eigen::Vector3d> gx(indices.size());
  std::vector<std::uint8_t> used(indices.size());
  auto huber = [huber_px](const Eigen::Vector3d& r) {
    const double n = r.norm();
    return n <= huber_px ? 1.0 : huber_px / n;
  };
  for (int it = 0; it < iterations; ++it) {
    // Schur complement: eliminate the points, solve the 6x6 pose system, back-substitute.
    Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const auto i = static_cast<std::size_t>(indices[k]);
      Eigen::Vector3d rp, rc;
      Eigen::Matrix<double, 3, 6> Jp_ref, Jc;
      used[k] =
          residual(X_ref[i], ref_obs[i], cam, I, rp, &Jp_ref) && residual(X_ref[i], obs[i], cam, T, rc, &Jc);
      if (!used[k]) continue;
      // d(projection)/dX: the translation columns are d/dp; d p_curr / d X_ref = R.
      const Eigen::Matrix3d Jx_ref = Jp_ref.rightCols<3>();
      const Eigen::Matrix3d Jx_cur = Jc.rightCols<3>() * T.linear();
      const double wcol = center_weight(obs[i], cam, center_weight_offset);
      const double wp = wcol * huber(rp), wc = wcol * huber(rc);
      Eigen::Matrix3d Hxx = wp * Jx_ref.transpose() * Jx_ref + wc * Jx_cur.transpose() * Jx_cur;
      Hxx_inv[k] = Hxx.inverse();
      Hpx[k] = wc * Jc.transpose() * Jx_cur;
      gx[k] = wp * Jx_ref.transpose() * rp + wc * Jx_cur.transpose() * rc;
      S.noalias() += wc * Jc.transpose() * Jc - Hpx[k] * Hxx_inv[k] * Hpx[k].transpose();
      g.noalias() += wc * Jc.transpose() * rc - Hpx[k] * Hxx_inv[k] * gx[k];
    }
    if (R_prior) {
      const double sc = 1.0 / prior_rad_per_px;
      S.topLeftCorner<3, 3>() += sc * sc * Eigen::Matrix3d::Identity();
      g.head<3>() += sc * sc * so3_log(T.linear() * R_prior->transpose());
    }
    const Eigen::Matrix<double, 6, 1> delta = -S.ldlt().solve(g);
    if (!delta.allFinite()) break;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      if (!used[k]) continue;
      const Eigen::Vector3d dx = -Hxx_inv[k] * (gx[k] + Hpx[k].transpose() * delta);
      if (dx.allFinite()) X_ref[static_cast<std::size_t>(indices[k])] += dx;
    }
    T = apply_increment(T, delta);
    if (delta.squaredNorm() < 1e-16) break;
  }
  return orthonormalized(T);
}

std::vector<int> find_inliers(const std::vector<Eigen::Vector3d>& X_ref,
                              const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                              const Eigen::Isometry3d& T, double threshold_px, double* rms_px) {
  std::vector<int> in;
  const double t2 = threshold_px * threshold_px;
  double sum = 0;
  for (std::size_t i = 0; i < X_ref.size(); ++i) {
    const double e2 = reprojection_error2(X_ref[i], obs[i], cam, T);
    if (e2 < t2) {
      in.push_back(static_cast<int>(i));
      sum += e2;
    }
  }
  if (rms_px) *rms_px = in.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(in.size()));
  return in;
}

RansacResult ransac_motion(const std::vector<Eigen::Vector3d>& X_ref,
                           const std::vector<StereoObservation>& obs, const StereoCamera& cam,
                           const Eigen::Isometry3d& T_init, const EgomotionConfig& config,
                           std::mt19937& rng) {
  RansacResult best;
  const int n = static_cast<int>(X_ref.size());
  if (n < 3) return best;
  best.T_curr_ref = T_init;
  best.inliers = find_inliers(X_ref, obs, cam, T_init, config.inlier_threshold_px, nullptr);
  std::uniform_int_distribution<int> pick(0, n - 1);
  // At least a few draws even when the prediction already explains most points.
  const int min_iterations = std::min(config.ransac_iterations, 20);
  int needed = config.ransac_iterations;
  for (int it = 0; it < std::clamp(needed, min_iterations, config.ransac_iterations); ++it) {
    std::vector<int> sample(3);
    sample[0] = pick(rng);
    do sample[1] = pick(rng);
    while (sample[1] == sample[0]);
    do sample[2] = pick(rng);
    while (sample[2] == sample[0] || sample[2] == sample[1]);
    const Eigen::Isometry3d T = refine_motion(X_ref, obs, cam, sample, T_init, 6,
                                              std::numeric_limits<double>::infinity(), nullptr, 1.0, 0.0);
    std::vector<int> in = find_inliers(X_ref, obs, cam, T, config.inlier_threshold_px, nullptr);
    if (in.size() > best.inliers.size()) {
      best.inliers = std::move(in);
      best.T_curr_ref = T;
      // Adaptive stop: enough iterations to draw one all-inlier triple with 99.9 % probability.
      const double w = static_cast<double>(best.inliers.size()) / n;
      const double p_good = w * w * w;
      needed = p_good >= 1.0 ? 0 : static_cast<int>(std::ceil(std::log(1e-3) / std::log(1.0 - p_good)));
    }
  }
  return best;
}

}  // namespace sov::egomotion::detail

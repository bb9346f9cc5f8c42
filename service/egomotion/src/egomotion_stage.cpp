#include "sov/egomotion/egomotion_stage.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "gyro.h"
#include "motion_solver.h"
#include "stereo_features.h"

namespace sov::egomotion {

using detail::StereoCamera;
using detail::StereoObservation;
using pipeline::MotionEstimate;
using pipeline::MotionSource;

namespace {

constexpr TimestampNs kMaxImuGapNs = 50'000'000;  // 10 missed samples at 200 Hz: the gyro is unusable
constexpr std::uint32_t kRansacSeed = 0x5eed;     // deterministic runs: same input, same output

Status invalid(const std::string& what) {
  return make_error(ErrorCode::kInvalidInput, "egomotion: " + what);
}

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

/// T scaled to another frame interval: the rotation vector and the translation times `s`.
Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& T, double s) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = detail::so3_exp(detail::so3_log(T.linear()) * s);
  out.translation() = T.translation() * s;
  return out;
}

/// Bounded memory and spread: tracks that crowd into a bucket (converging flow) beyond twice its
/// share are dropped, first come first kept (the older, longer tracks come first).
void cap_per_bucket(std::vector<cv::Point2f>& points, std::vector<float>& ur, cv::Size size, int bucket_px,
                    int per_bucket) {
  const int cols = (size.width + bucket_px - 1) / bucket_px;
  const int rows = (size.height + bucket_px - 1) / bucket_px;
  std::vector<int> count(static_cast<std::size_t>(cols * rows), 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int bx = std::clamp(static_cast<int>(points[i].x) / bucket_px, 0, cols - 1);
    const int by = std::clamp(static_cast<int>(points[i].y) / bucket_px, 0, rows - 1);
    if (++count[static_cast<std::size_t>(by * cols + bx)] > 2 * per_bucket) continue;
    points[n] = points[i];
    ur[n] = ur[i];
    ++n;
  }
  points.resize(n);
  ur.resize(n);
}

Eigen::Vector3d triangulate(const cv::Point2f& l, float ur, const StereoCamera& cam) {
  const double z = cam.f * cam.b / (static_cast<double>(l.x) - ur);
  return {(l.x - cam.cx) * z / cam.f, (l.y - cam.cy) * z / cam.f, z};
}

}  // namespace

Status validate_config(const EgomotionConfig& c) {
  if (c.bucket_px < 8 || c.bucket_px > 1024) return invalid("bucket_px must be 8..1024");
  if (c.features_per_bucket < 1 || c.features_per_bucket > 64)
    return invalid("features_per_bucket must be 1..64");
  if (!(c.corner_quality > 0) || c.corner_quality >= 1) return invalid("corner_quality must be in (0, 1)");
  if (!(c.min_corner_gradient >= 0)) return invalid("min_corner_gradient must be >= 0");
  if (c.min_feature_distance_px < 1) return invalid("min_feature_distance_px must be >= 1");
  if (c.max_disparity_px < 8 || c.max_disparity_px > 1024) return invalid("max_disparity_px must be 8..1024");
  if (!(c.min_disparity_px > 0) || c.min_disparity_px >= c.max_disparity_px)
    return invalid("min_disparity_px must be in (0, max_disparity_px)");
  if (c.stereo_patch_radius < 1 || c.stereo_patch_radius > 7)
    return invalid("stereo_patch_radius must be 1..7");
  if (!(c.stereo_uniqueness > 0) || c.stereo_uniqueness > 1)
    return invalid("stereo_uniqueness must be in (0, 1]");
  if (c.klt_window_px < 11 || c.klt_window_px > 51) return invalid("klt_window_px must be 11..51");
  if (c.klt_levels < 0 || c.klt_levels > 6) return invalid("klt_levels must be 0..6");
  if (c.ransac_iterations < 1 || c.ransac_iterations > 10000)
    return invalid("ransac_iterations must be 1..10000");
  if (!(c.inlier_threshold_px > 0)) return invalid("inlier_threshold_px must be > 0");
  if (c.gn_iterations < 1 || c.gn_iterations > 100) return invalid("gn_iterations must be 1..100");
  if (!(c.huber_px > 0)) return invalid("huber_px must be > 0");
  if (!std::isfinite(c.center_weight_offset)) return invalid("center_weight_offset must be finite");
  if (!(c.gyro_prior_rad_per_px > 0)) return invalid("gyro_prior_rad_per_px must be > 0");
  if (c.min_inliers < 3) return invalid("min_inliers must be >= 3");
  if (c.good_inliers <= c.min_inliers) return invalid("good_inliers must exceed min_inliers");
  if (c.min_inlier_ratio < 0 || c.min_inlier_ratio >= 1) return invalid("min_inlier_ratio must be in [0, 1)");
  if (!(c.max_rms_px > 0)) return invalid("max_rms_px must be > 0");
  if (!(c.max_gyro_disagreement_rad > 0)) return invalid("max_gyro_disagreement_rad must be > 0");
  if (c.gyro_bias_rate < 0 || c.gyro_bias_rate > 1) return invalid("gyro_bias_rate must be in [0, 1]");
  if (c.max_gyro_bias_rad_s < 0) return invalid("max_gyro_bias_rad_s must be >= 0");
  if (c.fallback_confidence < 0 || c.fallback_confidence > 1)
    return invalid("fallback_confidence must be in [0, 1]");
  if (c.max_reference_age < 0 || c.max_reference_age > 100)
    return invalid("max_reference_age must be 0..100");
  if (c.min_confidence_for_model < 0 || c.min_confidence_for_model > 1)
    return invalid("min_confidence_for_model must be in [0, 1]");
  return {};
}

/// The frame tracked from: its left pyramid, its features and their 3-D points in its cam0.
struct Reference {
  std::vector<cv::Mat> pyramid;
  std::vector<cv::Point2f> points;
  std::vector<Eigen::Vector3d> p_ref;
  std::vector<float> ur;  ///< right-image column of each point
  int age = 0;            ///< frames between the reference and the previous frame (0: it is the previous)
};

struct EgomotionStage::State {
  bool started = false;
  TimestampNs prev_t = 0;
  Reference ref;
  Eigen::Isometry3d T_prev_ref = Eigen::Isometry3d::Identity();
  bool have_velocity = false;
  Eigen::Isometry3d velocity_T_curr_prev = Eigen::Isometry3d::Identity();  ///< last confident motion
  double velocity_dt_s = 0;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< IMU frame, rad/s
  std::optional<recording::ImuSample> last_imu;
  std::vector<cv::Mat> spare_pyramid;
  detail::Workspace workspace;
  cv::Size frame_size;
  int consecutive_fallbacks = 0;
  std::mt19937 rng{kRansacSeed};
};

EgomotionStage::EgomotionStage(const EgomotionConfig& config, std::optional<cv::Matx44d> T_imu_cam0,
                               double budget_ms)
    : Stage("egomotion", budget_ms),
      config_(config),
      config_status_(validate_config(config)),
      state_(std::make_unique<State>()) {
  if (T_imu_cam0) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = (*T_imu_cam0)(r, c);
    R_imu_cam0_ = R;
  }
}

EgomotionStage::~EgomotionStage() = default;

Eigen::Vector3d EgomotionStage::gyro_bias() const {
  return state_->gyro_bias;
}

void EgomotionStage::reset() {
  state_ = std::make_unique<State>();
}

Result<MotionEstimate> EgomotionStage::process(const EgomotionInput& in) {
  // OpenCV reports what it cannot do by throwing; nothing may cross the component boundary.
  try {
    return process_frame(in);
  } catch (const cv::Exception& e) {
    reset();  // the state may be half updated
    return make_error(ErrorCode::kInternal, std::string("egomotion: OpenCV: ") + e.what());
  }
}

Result<MotionEstimate> EgomotionStage::process_frame(const EgomotionInput& in) {
  if (!config_status_) return config_status_.error();
  if (!in.frame) return invalid("no frame").error();
  const pipeline::RectifiedFrame& frame = *in.frame;
  const cv::Mat& left = frame.left_grey;
  const cv::Mat& right = frame.right_grey;
  const pipeline::RectifiedGeometry& g = frame.geometry;
  if (left.empty() || right.empty()) return invalid("empty left_grey or right_grey image").error();
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) return invalid("images must be 8-bit grey").error();
  if (left.size() != right.size() || left.size() != g.size)
    return invalid("left, right and geometry sizes differ").error();
  const int margin = config_.stereo_patch_radius + 1;
  if (left.cols < 4 * margin + 16 || left.rows < 4 * margin + 16) return invalid("images too small").error();
  if (!(g.f_px > 0) || !(g.baseline_m > 0) || !std::isfinite(g.cx) || !std::isfinite(g.cy))
    return invalid("geometry needs f_px > 0, baseline_m > 0 and a finite principal point").error();
  if (state_->started && frame.t <= state_->prev_t) return invalid("timestamps must increase").error();
  if (state_->started && state_->frame_size != left.size()) reset();  // another camera mode: start over
  State& s = *state_;

  const StereoCamera cam{g.f_px, g.cx, g.cy, g.baseline_m};
  const cv::Size win(config_.klt_window_px, config_.klt_window_px);
  // The buffers of a frame that is no longer needed: building into them again spares the page
  // faults of fresh multi-megabyte allocations every frame. Never reuse the caller's image memory
  // (tryReuseInputImage false): it may be a driver buffer that is overwritten after the call.
  std::vector<cv::Mat> pyramid = std::move(s.spare_pyramid);
  cv::buildOpticalFlowPyramid(left, pyramid, win, config_.klt_levels, /*withDerivatives=*/true,
                              cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, /*tryReuseInputImage=*/false);

  // With derivatives the pyramid alternates image, derivative: [3] is level 1's Scharr pair.
  cv::Mat half_deriv;
  if (config_.klt_levels >= 1) {
    half_deriv = pyramid[3];
  } else {
    cv::Mat half;
    cv::pyrDown(left, half);
    cv::Mat dx, dy;
    cv::Scharr(half, dx, CV_16S, 1, 0);
    cv::Scharr(half, dy, CV_16S, 0, 1);
    cv::merge(std::vector<cv::Mat>{dx, dy}, half_deriv);
  }
  MotionEstimate out;
  out.t = frame.t;
  out.index = frame.index;

  // Makes the current frame the reference: `kept` features (already stereo-matched, with their
  // points) plus new corners in the buckets they leave empty.
  auto new_reference = [&](std::vector<cv::Point2f> kept, std::vector<float> kept_ur) {
    cap_per_bucket(kept, kept_ur, left.size(), config_.bucket_px, config_.features_per_bucket);
    std::vector<cv::Point2f> fresh =
        detail::detect_bucketed(left.size(), half_deriv, kept, config_, margin, s.workspace);
    const std::vector<float> ur = detail::match_stereo(pyramid, left, right, fresh, config_, s.workspace);
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      if (ur[i] < 0) continue;
      kept.push_back(fresh[i]);
      kept_ur.push_back(ur[i]);
    }
    s.spare_pyramid = std::move(s.ref.pyramid);
    s.ref.pyramid = std::move(pyramid);
    s.ref.p_ref.clear();
    for (std::size_t i = 0; i < kept.size(); ++i)
      s.ref.p_ref.push_back(triangulate(kept[i], kept_ur[i], cam));
    s.ref.points = std::move(kept);
    s.ref.ur = std::move(kept_ur);
    s.ref.age = 0;
    s.T_prev_ref = Eigen::Isometry3d::Identity();
  };
  auto remember_imu = [&] {
    if (in.imu && !in.imu->empty()) s.last_imu = in.imu->back();
  };

  if (!s.started) {
    new_reference({}, {});
    s.started = true;
    s.frame_size = left.size();
    s.prev_t = frame.t;
    remember_imu();
    out.features = static_cast<int>(s.ref.points.size());
    return out;  // identity, kNone, confidence 0
  }
  const double dt = static_cast<double>(frame.t - s.prev_t) * 1e-9;

  // Gyro rotation of cam0 over (prev t, t]: X_imu = R_ic X_cam, so R_cam = R_ic^T R_imu R_ic.
  std::optional<Eigen::Matrix3d> R_gyro_imu;  // R_previmu_currimu, bias removed
  std::optional<Eigen::Matrix3d> R_gyro_curr_prev;
  if (R_imu_cam0_ && in.imu && !in.imu->empty()) {
    R_gyro_imu = detail::integrate_gyro(s.last_imu, *in.imu, s.prev_t, frame.t, s.gyro_bias, kMaxImuGapNs);
    if (R_gyro_imu) R_gyro_curr_prev = (R_imu_cam0_->transpose() * *R_gyro_imu * *R_imu_cam0_).transpose();
  }

  // Prediction: constant velocity, the gyro's rotation where there is one.
  Eigen::Isometry3d T_pred_curr_prev = s.have_velocity
                                           ? scale_motion(s.velocity_T_curr_prev, dt / s.velocity_dt_s)
                                           : Eigen::Isometry3d::Identity();
  if (R_gyro_curr_prev) T_pred_curr_prev.linear() = *R_gyro_curr_prev;
  const Eigen::Isometry3d T_pred_curr_ref = T_pred_curr_prev * s.T_prev_ref;

  // Temporal matching reference -> current, started at the predicted positions.
  std::vector<cv::Point2f> tracked;
  std::vector<std::size_t> tracked_ref;  // index into the reference
  if (!s.ref.points.empty()) {
    std::vector<cv::Point2f> pred(s.ref.points.size());
    for (std::size_t i = 0; i < pred.size(); ++i) {
      const Eigen::Vector3d p = T_pred_curr_ref * s.ref.p_ref[i];
      pred[i] = p.z() > 0.05 ? cv::Point2f(static_cast<float>(cam.f * p.x() / p.z() + cam.cx),
                                           static_cast<float>(cam.f * p.y() / p.z() + cam.cy))
                             : s.ref.points[i];
    }
    std::vector<std::uint8_t> status, back_status;
    std::vector<float> err;
    const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.01);
    cv::calcOpticalFlowPyrLK(s.ref.pyramid, pyramid, s.ref.points, pred, status, err, win, config_.klt_levels,
                             term, cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<cv::Point2f> back = s.ref.points;
    if (config_.fb_check_px > 0) {
      // Started at the reference positions a correct track needs no search: one level is enough.
      cv::calcOpticalFlowPyrLK(pyramid, s.ref.pyramid, pred, back, back_status, err, win,
                               std::min(1, config_.klt_levels), term, cv::OPTFLOW_USE_INITIAL_FLOW);
    }
    const float fb2 = static_cast<float>(config_.fb_check_px * config_.fb_check_px);
    for (std::size_t i = 0; i < pred.size(); ++i) {
      if (!status[i]) continue;
      if (config_.fb_check_px > 0) {
        const cv::Point2f d = back[i] - s.ref.points[i];
        if (!back_status[i] || d.dot(d) > fb2) continue;
      }
      const cv::Point2f& p = pred[i];
      if (p.x < margin || p.y < margin || p.x >= left.cols - margin || p.y >= left.rows - margin) continue;
      tracked.push_back(p);
      tracked_ref.push_back(i);
    }
  }

  const std::vector<float> ur = detail::match_stereo(pyramid, left, right, tracked, config_, s.workspace);
  std::vector<Eigen::Vector3d> p_ref;
  std::vector<StereoObservation> ref_obs, obs;
  std::vector<cv::Point2f> obs_points;
  std::vector<float> obs_ur;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    if (ur[i] < 0) continue;
    const std::size_t r = tracked_ref[i];
    p_ref.push_back(s.ref.p_ref[r]);
    ref_obs.push_back({s.ref.points[r].x, s.ref.points[r].y, s.ref.ur[r]});
    obs.push_back({tracked[i].x, tracked[i].y, ur[i]});
    obs_points.push_back(tracked[i]);
    obs_ur.push_back(ur[i]);
  }
  out.features = static_cast<int>(obs.size());

  // Robust estimation of T_curr_ref.
  bool accept = false;
  Eigen::Isometry3d T_curr_ref = T_pred_curr_ref;
  Eigen::Isometry3d T_vision = T_pred_curr_ref;
  std::vector<int> inliers;
  double rms = 0, disagreement = 0;
  std::optional<Eigen::Matrix3d> R_prior;
  if (R_gyro_curr_prev) R_prior = *R_gyro_curr_prev * s.T_prev_ref.linear();
  const detail::RansacResult rr = detail::ransac_motion(p_ref, obs, cam, T_pred_curr_ref, config_, s.rng);
  if (rr.inliers.size() >= 3) {
    // Vision alone first: the honest measurement the gyro is checked against and its bias learnt from.
    T_vision = detail::refine_motion(p_ref, obs, cam, rr.inliers, rr.T_curr_ref, config_.gn_iterations,
                                     config_.huber_px, nullptr, 1.0, config_.center_weight_offset);
    inliers = detail::find_inliers(p_ref, obs, cam, T_vision, config_.inlier_threshold_px, &rms);
    if (inliers.size() >= 3) {
      T_vision = detail::refine_motion(p_ref, obs, cam, inliers, T_vision, config_.gn_iterations,
                                       config_.huber_px, nullptr, 1.0, config_.center_weight_offset);
      inliers = detail::find_inliers(p_ref, obs, cam, T_vision, config_.inlier_threshold_px, &rms);
    }
    if (R_prior && inliers.size() >= 3)
      disagreement = detail::so3_log(T_vision.linear() * R_prior->transpose()).norm();
    T_curr_ref = T_vision;
    if (inliers.size() >= 3 && config_.two_view_refinement) {
      T_curr_ref = detail::refine_two_view(p_ref, ref_obs, obs, cam, inliers, T_vision, config_.gn_iterations,
                                           config_.huber_px, R_prior ? &*R_prior : nullptr,
                                           config_.gyro_prior_rad_per_px, config_.center_weight_offset);
    } else if (R_prior && inliers.size() >= 3) {
      T_curr_ref =
          detail::refine_motion(p_ref, obs, cam, inliers, T_vision, config_.gn_iterations, config_.huber_px,
                                &*R_prior, config_.gyro_prior_rad_per_px, config_.center_weight_offset);
    }
    const double ratio =
        obs.empty() ? 0.0 : static_cast<double>(inliers.size()) / static_cast<double>(obs.size());
    accept = static_cast<int>(inliers.size()) >= config_.min_inliers && ratio >= config_.min_inlier_ratio &&
             rms <= config_.max_rms_px && (!R_prior || disagreement <= config_.max_gyro_disagreement_rad);
    if (accept) {
      const double c_count =
          clamp01(static_cast<double>(static_cast<int>(inliers.size()) - config_.min_inliers) /
                  (config_.good_inliers - config_.min_inliers));
      const double c_ratio = clamp01((ratio - config_.min_inlier_ratio) / (0.8 - config_.min_inlier_ratio));
      const double c_rms = clamp01((config_.max_rms_px - rms) / (0.5 * config_.max_rms_px));
      const double c_gyro = R_prior ? clamp01(1.0 - disagreement / config_.max_gyro_disagreement_rad) : 1.0;
      // A vision estimate that passed the gates ranks above any gyro-only one.
      out.confidence = 0.3 + 0.7 * c_count * c_ratio * c_rms * c_gyro;
    }
  }

  if (accept) {
    out.T_curr_prev = T_curr_ref * s.T_prev_ref.inverse();
    out.source = R_prior ? MotionSource::kVisionImu : MotionSource::kVision;
    out.inliers = static_cast<int>(inliers.size());
    if (out.confidence >= config_.min_confidence_for_model) {
      s.have_velocity = true;
      s.velocity_T_curr_prev = out.T_curr_prev;
      s.velocity_dt_s = dt;
      if (R_gyro_imu && s.ref.age == 0) {
        // The gyro measures rate + bias; integrated with the current estimate it over-rotates by
        // (bias - estimate) * dt against vision.
        const Eigen::Matrix3d R_vis_imu =
            *R_imu_cam0_ * T_vision.linear().transpose() * R_imu_cam0_->transpose();
        const Eigen::Vector3d e = detail::so3_log(R_vis_imu.transpose() * *R_gyro_imu) / dt;
        s.gyro_bias += config_.gyro_bias_rate * e;
        s.gyro_bias =
            s.gyro_bias.cwiseMax(-config_.max_gyro_bias_rad_s).cwiseMin(config_.max_gyro_bias_rad_s);
      }
    }
    s.consecutive_fallbacks = 0;
    std::vector<cv::Point2f> kept;
    std::vector<float> kept_ur;
    for (int i : inliers) {
      kept.push_back(obs_points[static_cast<std::size_t>(i)]);
      kept_ur.push_back(obs_ur[static_cast<std::size_t>(i)]);
    }
    new_reference(std::move(kept), std::move(kept_ur));
  } else {
    // Fallback: the gyro's rotation, translation from the constant-velocity model.
    if (R_gyro_curr_prev) {
      out.T_curr_prev = T_pred_curr_prev;
      out.source = MotionSource::kImu;
      out.confidence = config_.fallback_confidence * std::pow(0.5, s.consecutive_fallbacks);
    } else {
      out.T_curr_prev = Eigen::Isometry3d::Identity();
      out.source = MotionSource::kNone;
      out.confidence = 0;
    }
    ++s.consecutive_fallbacks;
    if (s.ref.age < config_.max_reference_age && !s.ref.points.empty()) {
      // Keep the last good reference: the next good frame measures against it.
      s.T_prev_ref = out.T_curr_prev * s.T_prev_ref;
      ++s.ref.age;
      s.spare_pyramid = std::move(pyramid);
    } else {
      new_reference(obs_points, obs_ur);
    }
  }
  s.prev_t = frame.t;
  remember_imu();
  return out;
}

}  // namespace sov::egomotion

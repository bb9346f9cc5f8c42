#include "ground_plane.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "parallel_chunks.h"

namespace sov::segmentation {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinQ = -2.5;   ///< n . r of the nearest ground rows used (z >= h / 2.5)
constexpr double kMaxQ = -0.02;  ///< ... and of the farthest (near the horizon the line is noise)

/// The least work of a chunk of the parallel passes (parallel_chunks.h).
constexpr int kMinGridRowsPerChunk = 16;
constexpr int kMinHeightsPerChunk = 4;  ///< of the vote's lines: a height's row of intercepts

using Sample = GroundSample;

/// The grid's pixels with a disparity, in row order, into `out`. Chunks of grid rows in parallel:
/// each counts its samples, then writes them at its offset (chunk_offsets).
void grid_samples(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g, int step, double fb,
                  const Eigen::Vector3d& n0, std::vector<Sample>& out) {
  const double inv_f = 1.0 / g.f_px;
  const int first = step / 2;
  const Chunks chunks((disparity.rows - first + step - 1) / step, kMinGridRowsPerChunk);
  const std::vector<std::size_t> offset = chunk_offsets(chunks, [&](int, int begin, int end) {
    std::size_t n = 0;
    for (int v = first + begin * step; v < first + end * step; v += step) {
      const float* row = disparity.ptr<float>(v);
      for (int u = first; u < disparity.cols; u += step) n += row[u] > 0 ? 1 : 0;
    }
    return n;
  });
  if (out.capacity() < offset.back()) {
    // Grown with room to spare, without copying the old samples (all rewritten below).
    out.clear();
    out.reserve(offset.back() + offset.back() / 4);
  }
  out.resize(offset.back());
  parallel_chunks(chunks, [&](int chunk, int begin, int end) {
    std::size_t k = offset[static_cast<std::size_t>(chunk)];
    for (int v = first + begin * step; v < first + end * step; v += step) {
      const float* row = disparity.ptr<float>(v);
      const double y = (v + 0.5 - g.cy) * inv_f;  // pixel centre: FORMATS.md puts the origin at the corner
      for (int u = first; u < disparity.cols; u += step) {
        const float d = row[u];
        if (!(d > 0)) continue;
        const Eigen::Vector3d r((u + 0.5 - g.cx) * inv_f, y, 1.0);
        const double disp = d;
        out[k++] = {r, disp, r * (fb / disp), n0.dot(r)};
      }
    }
  });
}

/// The vote over a grid of lines (camera heights hs, outer, by intercepts cs): updates the best
/// line with the first of the grid's order whose score beats best_score, as the serial loops over
/// it would. The scores (integers: the same whichever thread counts them) in parallel.
template <typename Score>
void vote(const std::vector<double>& hs, const std::vector<double>& cs, double fb, const Score& score_of,
          std::vector<int>& scores, int& best_score, double& best_h, double& best_c) {
  scores.resize(hs.size() * cs.size());  // every one written below
  parallel_chunks(Chunks(static_cast<int>(hs.size()), kMinHeightsPerChunk), [&](int, int begin, int end) {
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      for (std::size_t j = 0; j < cs.size(); ++j) scores[i * cs.size() + j] = score_of(-fb / hs[i], cs[j]);
    }
  });
  for (std::size_t i = 0; i < hs.size(); ++i) {
    for (std::size_t j = 0; j < cs.size(); ++j) {
      const int score = scores[i * cs.size() + j];
      if (score > best_score) best_score = score, best_h = hs[i], best_c = cs[j];
    }
  }
}

/// The plane m . r = disparity (m = a * up + c * e_z) as a GroundModel; nullopt when degenerate.
std::optional<GroundModel> model_from_m(const Eigen::Vector3d& m, double fb) {
  const double norm = m.norm();
  if (!(norm > 1e-9)) return std::nullopt;
  GroundModel gm;
  gm.up = -m / norm;
  gm.d = fb / norm;
  gm.complete_frame();
  return gm;
}

/// Least squares of m . r_i = d_i over the samples within inlier_m of `plane`; returns the count.
int refine(const std::vector<Sample>& samples, double fb, double inlier_m, GroundModel* plane) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int n = 0;
  for (const Sample& s : samples) {
    if (std::abs(plane->height(s.X)) >= inlier_m) continue;
    A += s.r * s.r.transpose();
    b += s.r * s.disparity;
    ++n;
  }
  if (n < 3) return n;
  const Eigen::Vector3d m = A.ldlt().solve(b);
  if (auto fitted = model_from_m(m, fb)) *plane = *fitted;
  return n;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

}  // namespace

void GroundModel::complete_frame() {
  up.normalize();
  forward = Eigen::Vector3d::UnitZ() - up.z() * up;
  if (forward.norm() < 1e-6) forward = -Eigen::Vector3d::UnitY() - up.y() * up;  // looking straight down
  forward.normalize();
  right = forward.cross(up);
}

std::optional<GroundModel> fit_ground_plane(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                                            const Eigen::Vector3d& up_prior, bool narrow,
                                            const GroundConfig& config, int* inliers,
                                            GroundFitBuffers* buffers) {
  if (inliers) *inliers = 0;
  if (disparity.empty() || disparity.type() != CV_32FC1 || !(g.f_px > 0) || !(g.baseline_m > 0)) {
    return std::nullopt;
  }
  const double fb = g.f_px * g.baseline_m;
  const Eigen::Vector3d n0 = up_prior.normalized();
  GroundFitBuffers local;
  GroundFitBuffers& buf = buffers != nullptr ? *buffers : local;
  grid_samples(disparity, g, std::max(1, config.histogram_step), fb, n0, buf.samples);
  const std::vector<Sample>& samples = buf.samples;

  // The V-disparity with gravity-aligned rows: row q = n0 . r (constant along the horizon's
  // direction), column = disparity. The ground is the line disparity = a * q + c, a = -fb / height,
  // c = 0 when n0 is the true normal (a pitch error of the prior shows as c != 0).
  const double dq = config.histogram_step / g.f_px;
  double q_lo = kMaxQ, q_hi = kMinQ;
  for (const Sample& s : samples) {
    if (s.q >= kMinQ && s.q < kMaxQ) q_lo = std::min(q_lo, s.q), q_hi = std::max(q_hi, s.q);
  }
  if (q_hi <= q_lo) return std::nullopt;
  const int rows = static_cast<int>((q_hi - q_lo) / dq) + 1;
  const double bin = config.disparity_bin_px;
  const int cols = static_cast<int>(std::ceil(std::min(fb / 0.3, 4.0 * g.f_px) / bin)) + 1;
  // The buffers' memory, grown only: a frame's histogram is a view of the start of it.
  buf.hist.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
  cv::Mat hist(rows, cols, CV_32SC1, buf.hist.data());
  std::vector<int>& row_count = buf.row_count;
  row_count.assign(static_cast<std::size_t>(rows), 0);
  for (const Sample& s : samples) {
    if (s.q < kMinQ || s.q >= kMaxQ) continue;
    const int qi = static_cast<int>((s.q - q_lo) / dq), di = static_cast<int>(s.disparity / bin);
    if (qi >= 0 && qi < rows && di < cols) ++hist.at<int>(qi, di), ++row_count[static_cast<std::size_t>(qi)];
  }
  std::vector<int>& used_rows = buf.used_rows;
  used_rows.clear();
  for (int qi = 0; qi < rows; ++qi) {
    if (row_count[static_cast<std::size_t>(qi)] > 0) used_rows.push_back(qi);
  }
  // A line collects its rows' bins +-1.
  auto score_of = [&](double a, double c) {
    int score = 0;
    for (int qi : used_rows) {
      const double q = q_lo + (qi + 0.5) * dq;
      const int di = static_cast<int>((a * q + c) / bin);
      if (di < 1 || di + 1 >= cols) continue;
      const int* row = hist.ptr<int>(qi);
      score += row[di - 1] + row[di] + row[di + 1];
    }
    return score;
  };
  // Vote over lines, coarse to fine: camera heights from min to max (the fine step moves the line
  // by about a bin at q = -1) and an intercept range that is narrow when the prior is trusted.
  const double c_max = narrow ? 3.0 : 0.35 * fb;  // 0.35 fb: about 20 deg of pitch at 1.6 m
  const double c_step = narrow ? bin : 4 * bin;
  int best_score = 0;
  double best_h = 0, best_c = 0;
  std::vector<double>& hs = buf.hs;
  std::vector<double>& cs = buf.cs;
  hs.clear(), cs.clear();
  for (double h = config.min_height_m; h <= config.max_height_m; h *= 1.0 + 4 * bin * h / fb) hs.push_back(h);
  for (double c = -c_max; c <= c_max + 1e-9; c += 2 * c_step) cs.push_back(c);
  vote(hs, cs, fb, score_of, buf.scores, best_score, best_h, best_c);
  if (best_score > 0) {
    const double h_lo = best_h / (1.0 + 4 * bin * best_h / fb), h_hi = best_h * (1.0 + 4 * bin * best_h / fb);
    const double c_lo = best_c - 2 * c_step, c_hi = best_c + 2 * c_step;
    hs.clear(), cs.clear();
    for (double h = h_lo; h <= h_hi; h *= 1.0 + bin * h / fb) hs.push_back(h);
    for (double c = c_lo; c <= c_hi + 1e-9; c += c_step) cs.push_back(c);
    vote(hs, cs, fb, score_of, buf.scores, best_score, best_h, best_c);
  }
  const double best_a = -fb / std::max(best_h, 1e-6);
  if (best_score <= 0) return std::nullopt;
  auto plane = model_from_m(best_a * n0 + best_c * Eigen::Vector3d::UnitZ(), fb);
  if (!plane) return std::nullopt;
  // Least squares on the pixels within the inlier distance, twice (the second with the refined
  // plane's own inliers), then the final count.
  // The last pass uses half the inlier distance: a kerb's road 12-16 cm below, within inlier_m,
  // would otherwise tilt the plane towards it.
  refine(samples, fb, config.inlier_m * 2, &*plane);
  refine(samples, fb, config.inlier_m, &*plane);
  refine(samples, fb, config.inlier_m * 0.5, &*plane);
  int n = 0;
  for (const Sample& s : samples) {
    if (std::abs(plane->height(s.X)) < config.inlier_m) ++n;
  }
  if (inliers) *inliers = n;
  if (n < config.min_inliers || plane->d < config.min_height_m || plane->d > config.max_height_m) {
    return std::nullopt;
  }
  return plane;
}

void GroundTracker::touch_buffers(const cv::Size& size) {
  const int step = std::max(1, config_.histogram_step), first = step / 2;
  const auto grid = [&](int n) {
    return static_cast<std::size_t>(std::max(0, (n - first + step - 1) / step));
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  buffers_.samples.assign(grid(size.width) * grid(size.height), GroundSample(zero, 0, zero, 0));
  buffers_.samples.clear();
}

GroundEstimate GroundTracker::update(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                                     const std::optional<Eigen::Vector3d>& down_cam,
                                     const Eigen::Isometry3d& T_curr_prev, double motion_confidence) {
  // The prediction: the last plane moved into this frame (up' = R up, d' = d - up' . t).
  std::optional<GroundModel> predicted;
  if (last_) {
    GroundModel p = *last_;
    if (motion_confidence > 0) {
      p.up = T_curr_prev.linear() * last_->up;
      p.d = last_->d - p.up.dot(T_curr_prev.translation());
    }
    p.complete_frame();
    predicted = p;
  }
  Eigen::Vector3d prior = -Eigen::Vector3d::UnitY();
  bool narrow = false;
  if (down_cam) {
    prior = -*down_cam, narrow = true;
  } else if (predicted) {
    prior = predicted->up, narrow = true;
  }
  GroundEstimate out;
  auto measured = fit_ground_plane(disparity, g, prior, narrow, config_, &out.inliers, &buffers_);
  if (measured && down_cam && angle_deg(measured->up, -*down_cam) > config_.max_gravity_angle_deg) {
    measured.reset();  // not level enough to be walked on: a ramp of 10 deg is steep
    out.rejected = true;
  }
  const bool tracking = predicted && predicted_frames_ < config_.max_predicted_frames;
  if (measured && tracking &&
      (std::abs(measured->d - predicted->d) > config_.max_height_change_m ||
       angle_deg(measured->up, predicted->up) > config_.max_angle_change_deg)) {
    measured.reset();
    out.rejected = true;
  }
  if (measured) {
    last_ = measured;
    predicted_frames_ = 0;
    out.plane = measured;
    out.source = GroundSource::kMeasured;
  } else if (tracking) {
    last_ = predicted;
    ++predicted_frames_;
    out.plane = predicted;
    out.source = GroundSource::kPredicted;
  } else {
    last_.reset();
    predicted_frames_ = 0;
  }
  return out;
}

}  // namespace sov::segmentation

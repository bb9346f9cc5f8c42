#include "sov/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <span>
#include <sstream>
#include <string>

namespace sov::eval {

namespace fs = std::filesystem;

void TrajectoryAccumulator::add(TimestampNs t, const Eigen::Isometry3d& T_curr_prev) {
  TimedPose p;
  p.t = t;
  p.T_world_cam0 =
      poses_.empty() ? Eigen::Isometry3d::Identity() : poses_.back().T_world_cam0 * T_curr_prev.inverse();
  poses_.push_back(p);
}

std::vector<TimedPose> to_timed_poses(const std::vector<recording::PoseSample>& gt) {
  std::vector<TimedPose> out;
  out.reserve(gt.size());
  for (const recording::PoseSample& g : gt) {
    TimedPose p;
    p.t = g.t;
    const Eigen::Quaterniond q(g.q_wxyz[0], g.q_wxyz[1], g.q_wxyz[2], g.q_wxyz[3]);
    p.T_world_cam0.linear() = q.normalized().toRotationMatrix();
    p.T_world_cam0.translation() = Eigen::Vector3d(g.p[0], g.p[1], g.p[2]);
    out.push_back(p);
  }
  return out;
}

Result<TrajectoryMetrics> compare_trajectories(const std::vector<TimedPose>& estimate,
                                               const std::vector<TimedPose>& ground_truth,
                                               TimestampNs tolerance_ns) {
  // Pairs by timestamp; both lists are in time order.
  std::vector<std::pair<const TimedPose*, const TimedPose*>> pairs;
  std::size_t j = 0;
  for (const TimedPose& e : estimate) {
    while (j < ground_truth.size() && ground_truth[j].t < e.t - tolerance_ns) ++j;
    if (j < ground_truth.size() && std::llabs(ground_truth[j].t - e.t) <= tolerance_ns)
      pairs.emplace_back(&e, &ground_truth[j]);
  }
  if (pairs.size() < 2)
    return make_error(ErrorCode::kInvalidInput,
                      "trajectory: fewer than 2 frames match the ground truth in time");
  TrajectoryMetrics m;
  m.matched_frames = static_cast<int>(pairs.size());
  const Eigen::Isometry3d E0_inv = pairs.front().first->T_world_cam0.inverse();
  const Eigen::Isometry3d G0_inv = pairs.front().second->T_world_cam0.inverse();
  double sum2 = 0;
  Eigen::Vector3d prev_g = Eigen::Vector3d::Zero();
  for (const auto& [e, g] : pairs) {
    const Eigen::Isometry3d E = E0_inv * e->T_world_cam0;
    const Eigen::Isometry3d G = G0_inv * g->T_world_cam0;
    const double pe = (E.translation() - G.translation()).norm();
    const double re = Eigen::AngleAxisd(G.linear().transpose() * E.linear()).angle() * 180.0 / M_PI;
    m.path_length_m += (G.translation() - prev_g).norm();
    prev_g = G.translation();
    m.max_position_error_m = std::max(m.max_position_error_m, pe);
    m.max_rotation_error_deg = std::max(m.max_rotation_error_deg, re);
    sum2 += pe * pe;
    m.end_error_m = pe;
    m.end_rotation_error_deg = re;
  }
  m.rms_position_error_m = std::sqrt(sum2 / static_cast<double>(pairs.size()));
  m.end_drift_percent = m.path_length_m > 0 ? 100.0 * m.end_error_m / m.path_length_m : 0.0;
  return m;
}

}  // namespace sov::eval

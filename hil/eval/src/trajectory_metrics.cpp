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

namespace {

/// Seconds as text to nanoseconds, exactly for plain decimals ("1403715273.262142976": a double
/// holds only ~16 digits), through a double for other forms (exponents).
std::optional<TimestampNs> parse_seconds(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of("0123456789.") == std::string::npos &&
                     std::count(text.begin(), text.end(), '.') <= 1 && text.find_first_of("0123456789") != std::string::npos;
  if (plain) {
    const auto dot = text.find('.');
    const std::string whole = text.substr(0, dot);
    std::string frac = dot == std::string::npos ? "" : text.substr(dot + 1);
    if (whole.size() > 10) return std::nullopt;  // beyond year 2286 or garbage
    frac = frac.substr(0, std::min<std::size_t>(frac.size(), 9));
    frac.resize(9, '0');
    return (whole.empty() ? 0LL : std::stoll(whole)) * 1'000'000'000LL + std::stoll(frac);
  }
  std::istringstream ss(text);
  double s = 0;
  if (!(ss >> s) || !ss.eof() || !std::isfinite(s) || std::abs(s) > 9e9) return std::nullopt;
  return static_cast<TimestampNs>(std::llround(s * 1e9));
}

}  // namespace

Result<std::vector<TimedPose>> read_tum_trajectory(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": cannot open");
  std::vector<TimedPose> poses;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
    std::istringstream ss(line);
    std::string t_text;
    ss >> t_text;
    const std::optional<TimestampNs> t_ns = parse_seconds(t_text);
    if (!t_ns) return make_error(ErrorCode::kInvalidInput, where + "bad timestamp '" + t_text + "'");
    double v[8];
    v[0] = 0;
    for (double& x : std::span(v).subspan(1)) {
      if (!(ss >> x) || !std::isfinite(x)) return make_error(ErrorCode::kInvalidInput, where + "expected 8 numbers");
    }
    std::string rest;
    if (ss >> rest) return make_error(ErrorCode::kInvalidInput, where + "more than 8 values");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // file order qx qy qz qw
    if (std::abs(q.norm() - 1.0) > 1e-3)
      return make_error(ErrorCode::kInvalidInput, where + "quaternion is not unit length");
    TimedPose p;
    p.t = *t_ns;
    p.T_world_cam0.linear() = q.normalized().toRotationMatrix();
    p.T_world_cam0.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    if (!poses.empty() && p.t <= poses.back().t)
      return make_error(ErrorCode::kInvalidInput, where + "timestamps must increase");
    poses.push_back(p);
  }
  return poses;
}

Status write_tum_trajectory(const fs::path& file, const std::vector<TimedPose>& poses) {
  fs::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return make_error(ErrorCode::kIo, tmp.string() + ": cannot create");
    char buf[256];
    for (const TimedPose& p : poses) {
      const Eigen::Quaterniond q(p.T_world_cam0.linear());
      const Eigen::Vector3d& t = p.T_world_cam0.translation();
      // Integer arithmetic for the seconds so that nanoseconds survive exactly.
      const long long sec = p.t / 1'000'000'000, ns = p.t % 1'000'000'000;
      std::snprintf(buf, sizeof buf, "%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", sec, ns, t.x(), t.y(),
                    t.z(), q.x(), q.y(), q.z(), q.w());
      out << buf;
    }
    out.flush();
    if (!out) return make_error(ErrorCode::kIo, tmp.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) return make_error(ErrorCode::kIo, file.string() + ": " + ec.message());
  return {};
}

void TrajectoryAccumulator::add(TimestampNs t, const Eigen::Isometry3d& T_curr_prev) {
  TimedPose p;
  p.t = t;
  p.T_world_cam0 = poses_.empty() ? Eigen::Isometry3d::Identity() : poses_.back().T_world_cam0 * T_curr_prev.inverse();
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
                                               const std::vector<TimedPose>& ground_truth, TimestampNs tolerance_ns) {
  // Pairs by timestamp; both lists are in time order.
  std::vector<std::pair<const TimedPose*, const TimedPose*>> pairs;
  std::size_t j = 0;
  for (const TimedPose& e : estimate) {
    while (j < ground_truth.size() && ground_truth[j].t < e.t - tolerance_ns) ++j;
    if (j < ground_truth.size() && std::llabs(ground_truth[j].t - e.t) <= tolerance_ns)
      pairs.emplace_back(&e, &ground_truth[j]);
  }
  if (pairs.size() < 2)
    return make_error(ErrorCode::kInvalidInput, "trajectory: fewer than 2 frames match the ground truth in time");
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

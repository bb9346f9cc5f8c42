#include "sov/recording/tum_trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <span>
#include <sstream>

#include "sov/common/atomic_file.h"

namespace sov::recording {

namespace fs = std::filesystem;

namespace {

/// Seconds as text to nanoseconds, exactly for plain decimals ("1403715273.262142976": a double
/// holds only ~16 digits), through a double for other forms (exponents).
std::optional<TimestampNs> parse_seconds(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of("0123456789.") == std::string::npos &&
                     std::count(text.begin(), text.end(), '.') <= 1 &&
                     text.find_first_of("0123456789") != std::string::npos;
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
      if (!(ss >> x) || !std::isfinite(x))
        return make_error(ErrorCode::kInvalidInput, where + "expected 8 numbers");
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

std::string format_tum_line(const TimedPose& pose) {
  const Eigen::Quaterniond q(pose.T_world_cam0.linear());
  const Eigen::Vector3d& p = pose.T_world_cam0.translation();
  const TimestampNs abs_t = pose.t < 0 ? -pose.t : pose.t;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f", pose.t < 0 ? "-" : "",
                static_cast<long long>(abs_t / 1'000'000'000), static_cast<long long>(abs_t % 1'000'000'000),
                p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

Status write_tum_trajectory(const fs::path& file, const std::vector<TimedPose>& poses) {
  std::string text;
  for (const TimedPose& p : poses) text += format_tum_line(p) + "\n";
  return write_file_atomically(file, text);
}

}  // namespace sov::recording

#pragma once
// \brief The trajectory file of FORMATS.md (the TUM format): one line a frame,
// `t tx ty tz qx qy qz qw`, t in seconds, the pose T_world_cam0. Written by `sovd replay
// --trajectory`, read by the evaluation tools: one implementation of the format for both.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/result.h"
#include "sov/common/time.h"

namespace sov::recording {

/// \brief A pose T_world_cam0 at a time.
struct TimedPose {
  TimestampNs t = 0;
  Eigen::Isometry3d T_world_cam0 = Eigen::Isometry3d::Identity();
};

/// \brief One line (no newline). Seconds are printed from the integer nanoseconds
/// ("1403715273.262142976"): a double would round them at 1e9 s.
std::string format_tum_line(const TimedPose& pose);

/// \brief Reads a TUM trajectory; '#' lines and blank lines are skipped. The error names the file
/// and line (bad numbers, a non-unit quaternion, timestamps that do not increase).
Result<std::vector<TimedPose>> read_tum_trajectory(const std::filesystem::path& file);

/// \brief Writes a whole TUM trajectory atomically.
Status write_tum_trajectory(const std::filesystem::path& file, const std::vector<TimedPose>& poses);

}  // namespace sov::recording

#pragma once
// \brief Trajectory error metrics: an estimated trajectory (TUM file, FORMATS.md) against a
// recording's gt/poses.csv, both expressed relative to their first frame.

#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/result.h"
#include "sov/common/time.h"
#include "sov/recording/recording.h"

namespace sov::eval {

/// \brief A pose T_world_cam0 at a time.
struct TimedPose {
  TimestampNs t = 0;
  Eigen::Isometry3d T_world_cam0 = Eigen::Isometry3d::Identity();
};

/// \brief Reads a TUM trajectory: lines "t tx ty tz qx qy qz qw", t in seconds; '#' lines and
/// blank lines are skipped. The error names the file and line (bad numbers, a non-unit
/// quaternion, timestamps that do not increase).
Result<std::vector<TimedPose>> read_tum_trajectory(const std::filesystem::path& file);

/// \brief Writes a TUM trajectory atomically (nanosecond-exact seconds, 9 decimals).
Status write_tum_trajectory(const std::filesystem::path& file, const std::vector<TimedPose>& poses);

/// \brief The running product of frame-to-frame motions: T_world_curr = T_world_prev *
/// T_curr_prev^-1, the first frame being the world.
class TrajectoryAccumulator {
 public:
  void add(TimestampNs t, const Eigen::Isometry3d& T_curr_prev);
  const std::vector<TimedPose>& poses() const { return poses_; }

 private:
  std::vector<TimedPose> poses_;
};

/// \brief The gt poses (FORMATS.md gt/poses.csv) as TimedPoses.
std::vector<TimedPose> to_timed_poses(const std::vector<recording::PoseSample>& gt);

/// \brief Errors of an estimate against ground truth over the frames both have (timestamps equal
/// within the tolerance), both relative to the first such frame.
struct TrajectoryMetrics {
  int matched_frames = 0;
  double path_length_m = 0;          ///< along the ground truth
  double end_error_m = 0;            ///< position error at the last matched frame
  double end_drift_percent = 0;      ///< end_error_m / path_length_m * 100 (0 without motion)
  double max_position_error_m = 0;
  double rms_position_error_m = 0;
  double end_rotation_error_deg = 0;
  double max_rotation_error_deg = 0;
};

/// \brief Compares; an error when fewer than two frames match.
Result<TrajectoryMetrics> compare_trajectories(const std::vector<TimedPose>& estimate,
                                               const std::vector<TimedPose>& ground_truth,
                                               TimestampNs tolerance_ns = 1'000'000);

}  // namespace sov::eval

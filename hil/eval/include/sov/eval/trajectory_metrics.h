#pragma once
// \brief Trajectory error metrics: an estimated trajectory (TUM file, FORMATS.md) against a
// recording's gt/poses.csv, both expressed relative to their first frame.

#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/result.h"
#include "sov/common/time.h"
#include "sov/recording/recording.h"
#include "sov/recording/tum_trajectory.h"

namespace sov::eval {

// The trajectory file format lives with the other formats (sov/recording/tum_trajectory.h).
using recording::read_tum_trajectory;
using recording::TimedPose;
using recording::write_tum_trajectory;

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
  double path_length_m = 0;      ///< along the ground truth
  double end_error_m = 0;        ///< position error at the last matched frame
  double end_drift_percent = 0;  ///< end_error_m / path_length_m * 100 (0 without motion)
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

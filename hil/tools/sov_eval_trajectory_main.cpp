// sov-eval-trajectory: the errors of a trajectory (TUM) against a recording's ground-truth poses.

#include <iostream>

#include "sov/common/cli.h"
#include "sov/eval/trajectory_metrics.h"
#include "sov/recording/recording.h"

using namespace sov;

int main(int argc, char** argv) {
  cli::Parser p("sov-eval-trajectory", "--trajectory FILE --recording REC",
                "Compares the trajectory FILE (TUM: t tx ty tz qx qy qz qw, T_world_cam0) with REC's\n"
                "gt/poses.csv over the frames both have, both relative to their first frame, and prints\n"
                "the end-point drift (% of the distance travelled), the max and RMS position error and\n"
                "the rotation error, one 'name value' a line.");
  p.set_positionals("", 0, 0);
  p.add_option("--trajectory", "FILE", "the estimated trajectory (TUM)");
  p.add_option("--recording", "REC", "the recording with gt/poses.csv");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--trajectory") || !p.value("--recording")) {
    std::cerr << "sov-eval-trajectory: --trajectory and --recording are required\n";
    return cli::kUsageExit;
  }
  auto est = eval::read_tum_trajectory(*p.value("--trajectory"));
  if (!est) {
    std::cerr << "sov-eval-trajectory: " << est.error().message << "\n";
    return cli::kUsageExit;
  }
  auto rec = recording::RecordingReader::open(*p.value("--recording"));
  if (!rec) {
    std::cerr << "sov-eval-trajectory: " << rec.error().message << "\n";
    return cli::kUsageExit;
  }
  if (rec->gt_poses().empty()) {
    std::cerr << "sov-eval-trajectory: " << *p.value("--recording") << ": no gt/poses.csv\n";
    return cli::kUsageExit;
  }
  auto m = eval::compare_trajectories(*est, eval::to_timed_poses(rec->gt_poses()));
  if (!m) {
    std::cerr << "sov-eval-trajectory: " << m.error().message << "\n";
    return cli::kUsageExit;
  }
  std::cout << "matched_frames " << m->matched_frames << "\n"
            << "path_length_m " << m->path_length_m << "\n"
            << "end_error_m " << m->end_error_m << "\n"
            << "end_drift_percent " << m->end_drift_percent << "\n"
            << "max_position_error_m " << m->max_position_error_m << "\n"
            << "rms_position_error_m " << m->rms_position_error_m << "\n"
            << "end_rotation_error_deg " << m->end_rotation_error_deg << "\n"
            << "max_rotation_error_deg " << m->max_rotation_error_deg << "\n";
  return 0;
}

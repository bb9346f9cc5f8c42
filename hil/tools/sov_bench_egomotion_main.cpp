// sov-bench-egomotion: runs the egomotion stage over a recording as the pipeline would (rectify,
// grey, the IMU samples of (previous t, t]), times it, writes the trajectory (TUM) and, where the
// recording has ground truth, prints the trajectory errors.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "sov/common/cli.h"
#include "sov/egomotion/egomotion_stage.h"
#include "sov/eval/percentile.h"
#include "sov/eval/trajectory_metrics.h"
#include "sov/pipeline/rectify_stage.h"
#include "sov/recording/recording.h"

using namespace sov;

namespace {

const char* source_name(pipeline::MotionSource s) {
  switch (s) {
    case pipeline::MotionSource::kNone: return "none";
    case pipeline::MotionSource::kVision: return "vision";
    case pipeline::MotionSource::kVisionImu: return "vision+imu";
    case pipeline::MotionSource::kImu: return "imu";
  }
  return "?";
}

/// Applies "name=value[,name=value...]" to the config's numeric fields (for tuning runs).
Status apply_overrides(const std::string& text, egomotion::EgomotionConfig& c) {
  using C = egomotion::EgomotionConfig;
  const std::vector<std::pair<const char*, int C::*>> ints = {
      {"bucket_px", &C::bucket_px},
      {"features_per_bucket", &C::features_per_bucket},
      {"min_feature_distance_px", &C::min_feature_distance_px},
      {"max_disparity_px", &C::max_disparity_px},
      {"stereo_patch_radius", &C::stereo_patch_radius},
      {"klt_window_px", &C::klt_window_px},
      {"klt_levels", &C::klt_levels},
      {"ransac_iterations", &C::ransac_iterations},
      {"gn_iterations", &C::gn_iterations},
      {"min_inliers", &C::min_inliers},
      {"good_inliers", &C::good_inliers},
      {"max_reference_age", &C::max_reference_age}};
  const std::vector<std::pair<const char*, double C::*>> doubles = {
      {"corner_quality", &C::corner_quality},
      {"min_corner_gradient", &C::min_corner_gradient},
      {"min_disparity_px", &C::min_disparity_px},
      {"stereo_uniqueness", &C::stereo_uniqueness},
      {"fb_check_px", &C::fb_check_px},
      {"inlier_threshold_px", &C::inlier_threshold_px},
      {"huber_px", &C::huber_px},
      {"center_weight_offset", &C::center_weight_offset},
      {"gyro_prior_rad_per_px", &C::gyro_prior_rad_per_px},
      {"min_inlier_ratio", &C::min_inlier_ratio},
      {"max_rms_px", &C::max_rms_px},
      {"max_gyro_disagreement_rad", &C::max_gyro_disagreement_rad},
      {"gyro_bias_rate", &C::gyro_bias_rate},
      {"fallback_confidence", &C::fallback_confidence}};
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const auto eq = item.find('=');
    const std::string name = item.substr(0, eq);
    if (eq == std::string::npos)
      return make_error(ErrorCode::kInvalidInput, "--set: '" + item + "' is not name=value");
    std::istringstream vs(item.substr(eq + 1));
    double v = 0;
    if (!(vs >> v) || !vs.eof())
      return make_error(ErrorCode::kInvalidInput, "--set: bad value in '" + item + "'");
    bool found = false;
    for (const auto& [n, m] : ints)
      if (name == n) c.*m = static_cast<int>(v), found = true;
    for (const auto& [n, m] : doubles)
      if (name == n) c.*m = v, found = true;
    if (name == "two_view_refinement") c.two_view_refinement = v != 0, found = true;
    if (!found) return make_error(ErrorCode::kInvalidInput, "--set: unknown parameter '" + name + "'");
  }
  return egomotion::validate_config(c);
}

using eval::percentile;

/// CPU time of the whole process (all threads), ms: unlike the wall clock it does not count the
/// time other programs on a shared machine take the cores away.
double process_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-bench-egomotion",
      "REC [--trajectory OUT] [--frames N] [--no-imu] [--threads N] [--set NAME=V,...]",
      "Runs the egomotion stage (default config unless --set) over recording REC, frame by frame with the\n"
      "IMU samples since the previous frame, and prints the median and 95th percentile time a\n"
      "frame (the stage alone), the count of each motion source and, with ground truth, the\n"
      "trajectory errors. --trajectory writes the trajectory (TUM, FORMATS.md).");
  p.set_positionals("REC", 1, 1);
  p.add_option("--trajectory", "OUT", "write the trajectory T_world_cam0 (TUM) to OUT");
  p.add_option("--frames", "N", "the first N frames only");
  p.add_switch("--no-imu", "ignore the IMU (vision only)");
  p.add_option("--set", "NAME=V[,...]",
               "override EgomotionConfig fields (egomotion_stage.h), e.g. klt_window_px=15");
  p.add_option("--threads", "N", "OpenCV worker threads (cv::setNumThreads; default: OpenCV's choice)");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  auto frames_opt = p.int_value("--frames", 1, 10'000'000);
  if (!frames_opt) {
    std::cerr << "sov-bench-egomotion: " << frames_opt.error().message << "\n";
    return cli::kUsageExit;
  }
  auto threads = p.int_value("--threads", 1, 256);
  if (!threads) {
    std::cerr << "sov-bench-egomotion: " << threads.error().message << "\n";
    return cli::kUsageExit;
  }
  if (*threads) cv::setNumThreads(static_cast<int>(**threads));
  auto rec = recording::RecordingReader::open(p.positionals()[0]);
  if (!rec) {
    std::cerr << "sov-bench-egomotion: " << rec.error().message << "\n";
    return cli::kUsageExit;
  }
  const recording::StereoCalibration& calib = rec->calibration();
  pipeline::RectifyStage rectify(calib, 1000.0);
  const auto T_imu_cam0 = p.has("--no-imu") ? std::nullopt : calib.T_imu_cam0;
  egomotion::EgomotionConfig config;
  if (auto set = p.value("--set")) {
    if (auto s = apply_overrides(*set, config); !s) {
      std::cerr << "sov-bench-egomotion: " << s.error().message << "\n";
      return cli::kUsageExit;
    }
  }
  egomotion::EgomotionStage stage(config, T_imu_cam0, 15.0);

  std::size_t n = rec->frame_count();
  if (*frames_opt) n = std::min<std::size_t>(n, static_cast<std::size_t>(**frames_opt));
  recording::ImuSlicer imu(rec->imu());
  std::vector<double> ms, cpu;
  std::map<pipeline::MotionSource, int> sources;
  double confidence_sum = 0;
  eval::TrajectoryAccumulator trajectory;
  for (std::size_t i = 0; i < n; ++i) {
    auto images = rec->load_frame(i);
    if (!images) {
      std::cerr << "sov-bench-egomotion: " << images.error().message << "\n";
      return 1;
    }
    pipeline::StereoFrame sf{images->t, static_cast<std::int64_t>(i), images->left, images->right, {}};
    // The first frame gets the samples of the second before it, later ones those of (prev t, t].
    const TimestampNs from = i == 0 ? images->t - 1'000'000'000 : rec->frame(i - 1).t;
    sf.imu = imu.next(from, images->t);
    auto rect = rectify.process(sf);
    if (!rect) {
      std::cerr << "sov-bench-egomotion: frame " << i << ": " << rect.error().message << "\n";
      return 1;
    }
    const egomotion::EgomotionInput in{&*rect, &sf.imu};
    const auto start = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_ms();
    auto est = stage.process(in);
    const double cpu_ms = process_cpu_ms() - cpu0;
    const double t_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!est) {
      std::cerr << "sov-bench-egomotion: frame " << i << ": " << est.error().message << "\n";
      return 1;
    }
    if (i > 0) {  // the first frame only detects
      ms.push_back(t_ms);
      cpu.push_back(cpu_ms);
    }
    ++sources[est->source];
    confidence_sum += est->confidence;
    trajectory.add(est->t, est->T_curr_prev);
  }
  std::cout << "OpenCV threads " << cv::getNumThreads() << ", frames " << n << " (" << calib.image_width
            << "x" << calib.image_height << ")" << (T_imu_cam0 ? ", with IMU" : ", vision only") << "\n";
  std::cout << "ms/frame median " << percentile(ms, 50) << " p95 " << percentile(ms, 95) << " max "
            << percentile(ms, 100) << " (wall clock); CPU ms/frame, all threads: median "
            << percentile(cpu, 50) << " p95 " << percentile(cpu, 95) << "\n";
  std::cout << "sources";
  for (const auto& [s, c] : sources) std::cout << " " << source_name(s) << "=" << c;
  std::cout << "\nmean confidence " << (n ? confidence_sum / static_cast<double>(n) : 0.0) << "\n";
  if (T_imu_cam0) {
    const Eigen::Vector3d b = stage.gyro_bias();
    std::cout << "gyro bias estimate (IMU frame, rad/s) " << b.x() << " " << b.y() << " " << b.z() << "\n";
  }
  if (auto out = p.value("--trajectory")) {
    if (auto s = eval::write_tum_trajectory(*out, trajectory.poses()); !s) {
      std::cerr << "sov-bench-egomotion: " << s.error().message << "\n";
      return 1;
    }
  }
  if (!rec->gt_poses().empty()) {
    auto m = eval::compare_trajectories(trajectory.poses(), eval::to_timed_poses(rec->gt_poses()));
    if (m) {
      std::cout << "path " << m->path_length_m << " m, end error " << m->end_error_m << " m ("
                << m->end_drift_percent << " %), max " << m->max_position_error_m << " m, rms "
                << m->rms_position_error_m << " m, rotation end " << m->end_rotation_error_deg << " deg max "
                << m->max_rotation_error_deg << " deg\n";
    }
  }
  return 0;
}

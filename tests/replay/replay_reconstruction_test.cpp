// The reconstruction through the replay outputs of FORMATS.md, as the bench measures it: a short
// simulated walk replayed by `sovd replay` with --trajectory and --fused-depth-dir, scored against
// the simulator's ground truth.

#include <opencv2/imgcodecs.hpp>

#include "sov/eval/trajectory_metrics.h"
#include "sov/recording/recording.h"
#include "test_support.h"

namespace sov::replay {
namespace {

namespace fs = std::filesystem;

TEST(SovdReplayReconstruction, ASimulatedWalkGivesItsTrajectoryAndAConfidentFusedDepth) {
  test::TempDir tmp;
  const fs::path rec = tmp / "rec";
  const int frames = 12;
  const auto sim =
      test::run_command((test::bin_dir() / "sov-sim").string() + " --scenario street --seed 2 --frames " +
                            std::to_string(frames) + " --width 640 --height 360 --out " + rec.string(),
                        tmp.path());
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto r =
      test::run_command((test::bin_dir() / "sovd").string() + " replay " + rec.string() + " --trajectory " +
                            (tmp / "traj.txt").string() + " --fused-depth-dir " + (tmp / "fused").string(),
                        tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;

  auto reader = recording::RecordingReader::open(rec);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto estimate = eval::read_tum_trajectory(tmp / "traj.txt");
  ASSERT_TRUE(estimate.ok()) << estimate.error().message;
  ASSERT_EQ(estimate->size(), static_cast<std::size_t>(frames));
  auto m = eval::compare_trajectories(*estimate, eval::to_timed_poses(reader->gt_poses()));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->matched_frames, frames);
  EXPECT_GT(m->path_length_m, 0.8) << "the walk moves about 1.3 m/s";
  // The bound is 5 cm over 30 frames; this walk is 12.
  EXPECT_LT(m->max_position_error_m, 0.05);

  for (int i = 0; i < frames; ++i) {
    const TimestampNs t = reader->frames()[static_cast<std::size_t>(i)].t;
    const cv::Mat fused =
        cv::imread((tmp / "fused" / (std::to_string(t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(fused.type(), CV_16UC1) << "frame " << i;
    ASSERT_EQ(fused.size(), cv::Size(640, 360));
    auto gt = reader->load_gt_depth(static_cast<std::size_t>(i));
    ASSERT_TRUE(gt.ok()) << gt.error().message;
    cv::Mat both = (fused > 0) & (*gt > 0);
    const int n = cv::countNonZero(both);
    if (i < 4) {
      // Nothing is confident before it has been seen in five frames.
      EXPECT_EQ(cv::countNonZero(fused), 0) << "frame " << i;
      continue;
    }
    EXPECT_GT(n, 640 * 360 / 5) << "frame " << i << ": the fused model covers a good part of the view";
    cv::Mat f32, g32, rel;
    fused.convertTo(f32, CV_32F);
    gt->convertTo(g32, CV_32F);
    cv::absdiff(f32, g32, rel);
    cv::divide(rel, g32, rel);
    EXPECT_LT(cv::mean(rel, both)[0], 0.05) << "frame " << i << ": mean relative deviation";
  }
}

}  // namespace
}  // namespace sov::replay

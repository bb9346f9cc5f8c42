#include "sov/replay/replay.h"

#include <chrono>
#include <limits>

#include "live_belt.h"
#include "replay_outputs.h"
#include "sov/recording/recording.h"

namespace sov::replay {

Result<ReplaySummary> run_replay(const ReplayOptions& options, const FrameObserver& observer) {
  auto reader = recording::RecordingReader::open(options.recording);
  if (!reader) return reader.error();

  ReplayOutputs outputs({options.scene_log, options.disparity_dir, options.fused_depth_dir,
                         options.trajectory, options.labels_dir, options.belt_log, options.audio_wav});
  std::unique_ptr<LiveBelt> belt;
  if (options.belt_spec) {
    auto b = LiveBelt::open(*options.belt_spec);
    if (!b) return b.error();
    belt = std::move(*b);
  }
  if (auto s = outputs.open(); !s) return s.error();

  pipeline::Pipeline pipe(reader->calibration(), options.config);
  ReplaySummary summary;
  const std::size_t n =
      options.max_frames < 0
          ? reader->frame_count()
          : std::min<std::size_t>(reader->frame_count(), static_cast<std::size_t>(options.max_frames));
  recording::ImuSlicer imu(reader->imu());
  TimestampNs previous_t = std::numeric_limits<TimestampNs>::min();
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    auto images = reader->load_frame(i);
    if (!images) return images.error();
    pipeline::StereoFrame frame{
        images->t, static_cast<std::int64_t>(i), std::move(images->left), std::move(images->right), {}};
    // The IMU samples of (previous frame, this frame]: what the daemon's IMU thread delivers.
    frame.imu = imu.next(previous_t, frame.t);
    previous_t = frame.t;
    if (belt) belt->pace(frame.t);
    const auto started = std::chrono::steady_clock::now();
    pipeline::PipelineOutput out = pipe.process(frame);
    if (belt) belt->offer(out.scene, started);
    if (out.scene.health != Health::kOk) ++summary.frames_not_ok;
    if (auto s = outputs.add_scene(out.scene); !s) return s.error();
    if (auto s = outputs.add_disparity(frame.t, out.disparity.disparity); !s) return s.error();
    if (auto s = outputs.add_fused_depth(frame.t, out.fused_depth_m); !s) return s.error();
    if (auto s = outputs.add_pose(frame.t, out.T_world_cam0); !s) return s.error();
    if (auto s = outputs.add_labels(frame.t, out.labels); !s) return s.error();
    if (observer) observer(frame, out);
    ++summary.frames;
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.fps = summary.wall_s > 0 ? static_cast<double>(summary.frames) / summary.wall_s : 0.0;
  for (const pipeline::StageBase* stage : pipe.stages()) {
    summary.stages.push_back({stage->name(), stage->budget_ms(), stage->stats().percentile_ms(50),
                              stage->stats().percentile_ms(95), stage->stats().overruns(),
                              stage->stats().failures()});
  }
  if (belt) summary.belt_status = belt->finish();
  if (auto s = outputs.commit(); !s) return s.error();
  return summary;
}

}  // namespace sov::replay

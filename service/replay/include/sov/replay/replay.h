#pragma once
// \brief `sovd replay`: the pipeline on a recording, every frame, as fast as it can go, writing the
// outputs of FORMATS.md. Outputs appear only complete: the scene log is renamed into place at the
// end, and files written by a replay that fails are removed.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sov/common/result.h"
#include "sov/pipeline/pipeline.h"

namespace sov::replay {

struct ReplayOptions {
  std::filesystem::path recording;
  std::optional<std::filesystem::path> scene_log;
  std::optional<std::filesystem::path> disparity_dir;
  std::optional<std::filesystem::path> fused_depth_dir;
  std::optional<std::filesystem::path> trajectory;
  /// One uint16 PNG a frame of the scene labels (sov/scene/labels.h): 65535 ground, object ids.
  std::optional<std::filesystem::path> labels_dir;
  /// The belt frames the daemon would send, one JSON line each (docs/formats.md, "Belt log").
  std::optional<std::filesystem::path> belt_log;
  /// Drive a belt (make_transport spec, e.g. serial:/dev/pts/3) live: frames are paced to the
  /// recording's timestamps and each scene goes out through BeltLink on its own thread, on the wall
  /// clock (a scene the pipeline delivers more than 200 ms after its frame started is dropped).
  std::optional<std::string> belt_spec;
  /// 48 kHz stereo WAV of the spatial audio (sov/audio), sample-accurate with the scene timestamps.
  std::optional<std::filesystem::path> audio_wav;
  std::int64_t max_frames = -1;  ///< < 0: every frame
  pipeline::PipelineConfig config;
};

struct StageSummary {
  std::string name;
  double budget_ms = 0;
  double median_ms = 0;
  double p95_ms = 0;
  std::uint64_t overruns = 0;
  std::uint64_t failures = 0;
};

struct ReplaySummary {
  std::size_t frames = 0;
  double wall_s = 0;
  double fps = 0;
  std::size_t frames_not_ok = 0;
  std::vector<StageSummary> stages;
  std::string belt_status;  ///< with belt_spec: the link's status at the end (format_link_status)
};

/// Called after each frame with the pipeline's output (for viewers and tests); may be empty.
using FrameObserver = std::function<void(const pipeline::StereoFrame&, const pipeline::PipelineOutput&)>;

/// Replays the recording. A bad recording returns kInvalidInput/kNotFound with the reader's
/// message (the file and line) before any output is written.
Result<ReplaySummary> run_replay(const ReplayOptions& options, const FrameObserver& observer = {});

}  // namespace sov::replay

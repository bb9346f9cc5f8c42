#pragma once
// \brief Offline rendering of a replayed scene sequence, sample-accurate with the scene
// timestamps: the frame at t sounds from sample round((t - t0) * rate) on, t0 the first frame's t.
// Deterministic (no clocks, no threads): the same scenes give the same samples.

#include <cstdint>
#include <vector>

#include "sov/audio/audio_engine.h"
#include "sov/audio/audio_sink.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::audio {

class SceneAudioTrack {
 public:
  SceneAudioTrack(AudioEngine& engine, AudioSink& sink) : engine_(engine), sink_(sink) {}

  /// Renders up to this frame's start sample, then hands the frame over. Frames come in time order.
  Status add(const scene::SceneFrame& frame);
  /// Renders tail_s seconds after the last frame and closes the sink.
  Status finish(double tail_s);

  /// The sample at which a frame at t starts.
  std::int64_t sample_of(TimestampNs t) const;
  std::int64_t samples_written() const { return written_; }

 private:
  Status render_until(std::int64_t sample);
  AudioEngine& engine_;
  AudioSink& sink_;
  bool started_ = false;
  TimestampNs t0_ = 0;
  std::int64_t written_ = 0;
  std::vector<float> block_;
};

}  // namespace sov::audio

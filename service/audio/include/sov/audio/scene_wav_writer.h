#pragma once
// \brief `--audio-wav`: the audio of a replayed scene sequence as a 48 kHz stereo WAV, sample-accurate
// with the scene timestamps and deterministic (SceneAudioTrack into a WavFileSink). The file appears
// only at commit(); destroyed before, it leaves nothing.

#include <filesystem>
#include <memory>

#include "sov/audio/audio_config.h"
#include "sov/audio/audio_engine.h"
#include "sov/audio/scene_audio_track.h"
#include "sov/audio/wav_file.h"

namespace sov::audio {

class SceneWavWriter {
 public:
  static Result<std::unique_ptr<SceneWavWriter>> open(const std::filesystem::path& path,
                                                      const AudioConfig& config = {});
  Status add(const scene::SceneFrame& frame);
  /// Renders the last frame for as long as the frame interval before it (0.1 s for a single
  /// frame), then writes the file.
  Status commit();

 private:
  SceneWavWriter() = default;
  std::unique_ptr<AudioEngine> engine_;
  std::unique_ptr<WavFileSink> sink_;
  std::unique_ptr<SceneAudioTrack> track_;
  TimestampNs last_t_ = 0;
  TimestampNs last_interval_ns_ = 100'000'000;
  bool any_ = false;
};

}  // namespace sov::audio

#include "sov/audio/scene_wav_writer.h"

namespace sov::audio {

Result<std::unique_ptr<SceneWavWriter>> SceneWavWriter::open(const std::filesystem::path& path,
                                                             const AudioConfig& config) {
  std::unique_ptr<SceneWavWriter> w(new SceneWavWriter());
  auto engine = AudioEngine::create(config);
  if (!engine) return engine.error();
  w->engine_ = std::move(*engine);
  w->sink_ = std::make_unique<WavFileSink>(path, config.sample_rate);
  if (auto s = w->sink_->open(); !s) return s.error();
  w->track_ = std::make_unique<SceneAudioTrack>(*w->engine_, *w->sink_);
  return w;
}

Status SceneWavWriter::add(const scene::SceneFrame& frame) {
  if (any_ && frame.t > last_t_) last_interval_ns_ = frame.t - last_t_;
  any_ = true;
  last_t_ = frame.t;
  return track_->add(frame);
}

Status SceneWavWriter::commit() {
  return track_->finish(static_cast<double>(last_interval_ns_) * 1e-9);
}

}  // namespace sov::audio

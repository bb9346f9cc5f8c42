#include "sov/audio/audio_engine.h"

#include "sov/audio/prompt_player.h"
#include "sov/audio/scene_encoder.h"

namespace sov::audio {

Result<std::unique_ptr<AudioEngine>> AudioEngine::create(const AudioConfig& config) {
  const std::string path = config.sofa_path.empty() ? kDefaultSofaPath : config.sofa_path;
  auto hrtf = HrtfSet::open(path, config.sample_rate, config.hrir_taps);
  if (!hrtf) return hrtf.error();
  return std::unique_ptr<AudioEngine>(new AudioEngine(config, std::move(*hrtf)));
}

AudioEngine::AudioEngine(const AudioConfig& config, std::unique_ptr<HrtfSet> hrtf)
    : config_(config),
      hrtf_(std::move(hrtf)),
      handoff_(std::make_unique<TripleBuffer<SoundScene>>()),
      renderer_(config) {}

AudioEngine::~AudioEngine() = default;

void AudioEngine::submit(const scene::SceneFrame& frame, bool beacon_requested) {
  SoundScene& slot = handoff_->write_slot();
  encode_scene(frame, config_, beacon_requested, slot);
  for (std::size_t i = 0; i < slot.count; ++i) hrtf_->filter(slot.sources[i].direction, slot.hrirs[i]);
  slot.t = frame.t;
  slot.published_ns = monotonic_now_ns();
  handoff_->publish();
}

void AudioEngine::render(float* out, std::size_t frames) {
  if (handoff_->fetch()) {
    const SoundScene& scene = handoff_->read_slot();
    renderer_.set_scene(scene);
    pickup_delay_ns_.store(monotonic_now_ns() - scene.published_ns, std::memory_order_relaxed);
  }
  // Alerts pre-empt the prompts too: a prompt waits (or pauses) while an alert sounds.
  const bool prompting = prompts_ && !renderer_.alert_active();
  renderer_.set_duck(prompting && prompts_->speaking() ? static_cast<float>(config_.prompt_duck_gain) : 1.f);
  renderer_.render(out, frames);
  if (prompting) prompts_->mix(out, frames);
}

}  // namespace sov::audio

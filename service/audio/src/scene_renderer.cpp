#include "sov/audio/scene_renderer.h"

#include <algorithm>
#include <cmath>

#include "voice.h"
#include "wavetable.h"

namespace sov::audio {

namespace {

/// Identity up to 0.7, then a tanh knee towards 1: many loud sources near one ear never clip
/// (memoryless and continuous in value and slope, so it adds no click).
float soft_limit(float x) {
  constexpr float kKnee = 0.7f;
  const float a = std::abs(x);
  if (a <= kKnee) return x;
  const float y = kKnee + (1.f - kKnee) * std::tanh((a - kKnee) / (1.f - kKnee));
  return x < 0 ? -y : y;
}

}  // namespace

SceneRenderer::SceneRenderer(const AudioConfig& config)
    : config_(config),
      tables_(std::make_unique<std::array<Wavetable, kSoundKindCount>>()),
      voices_(std::make_unique<std::array<Voice, kVoices>>()) {
  config_.block_frames = std::clamp(config_.block_frames, 1, kMaxBlockFrames);
  for (std::size_t k = 0; k < kSoundKindCount; ++k) (*tables_)[k] = Wavetable::of(config_.sound_set[k]);
}

SceneRenderer::~SceneRenderer() = default;

Voice* SceneRenderer::find_voice(std::int64_t key) {
  for (auto& v : *voices_) {
    if (v.active() && v.key() == key) return &v;
  }
  return nullptr;
}

Voice* SceneRenderer::free_voice() {
  for (auto& v : *voices_) {
    if (!v.active()) return &v;
  }
  return nullptr;
}

void SceneRenderer::set_scene(const SoundScene& scene) {
  for (auto& v : *voices_) {
    if (!v.active()) continue;
    bool kept = false;
    for (std::size_t i = 0; i < scene.count && !kept; ++i) {
      kept = scene.sources[i].key == v.key() && scene.sources[i].kind == v.source().kind;
    }
    if (!kept) v.release();
  }
  for (std::size_t i = 0; i < scene.count; ++i) {
    const SoundSource& s = scene.sources[i];
    Voice* v = find_voice(s.key);
    if (v && v->source().kind == s.kind) {
      v->update(s, scene.hrirs[i], config_.block_frames);
      continue;
    }
    v = free_voice();
    if (!v) continue;  // every voice busy fading out: this source starts with the next scene
    const auto k = static_cast<std::size_t>(s.kind);
    v->start(s, scene.hrirs[i], &(*tables_)[k], &config_.sound_set[k]);
  }
}

double SceneRenderer::scan_radius_m(std::uint64_t clock) const {
  if (config_.scan_speed_mps <= 0 || config_.scan_range_m <= 0) return 0;
  const double period_s = config_.scan_range_m / config_.scan_speed_mps;
  const double t = static_cast<double>(clock) / config_.sample_rate;
  return config_.scan_speed_mps * std::fmod(t, period_s);
}

void SceneRenderer::render(float* out, std::size_t frames) {
  std::fill(out, out + 2 * frames, 0.f);
  std::size_t done = 0;
  while (done < frames) {
    const int n = static_cast<int>(std::min<std::size_t>(frames - done, config_.block_frames));
    render_block(out + 2 * done, n);
    done += static_cast<std::size_t>(n);
  }
}

bool SceneRenderer::alert_active() const {
  for (const auto& v : *voices_) {
    if (v.active() && v.source().alert) return true;
  }
  return false;
}

void SceneRenderer::render_block(float* out, int frames) {
  const double rate = config_.sample_rate;
  const bool alert = alert_active();
  const double radius = scan_radius_m(clock_);
  const double ping_m = config_.scan_speed_mps * config_.scan_ping_s;
  for (auto& v : *voices_) {
    if (!v.active()) continue;
    const SoundSource& s = v.source();
    float gate = 1.f;
    if (alert && !s.alert) gate = 0.f;  // alerts pre-empt everything else
    if (config_.mode == EncodingMode::kScanning && s.scanned) {
      const bool reached = radius >= s.distance_m && radius < s.distance_m + ping_m;
      if (!reached) gate = 0.f;
    }
    v.render(out, frames, rate, gate, clock_);
  }
  const auto master = static_cast<float>(config_.master_gain);
  for (int n = 0; n < frames; ++n) {
    duck_ += 0.001f * (duck_target_ - duck_);
    out[2 * n] = soft_limit(out[2 * n] * master * duck_);
    out[2 * n + 1] = soft_limit(out[2 * n + 1] * master * duck_);
  }
  clock_ += static_cast<std::uint64_t>(frames);
}

}  // namespace sov::audio

#pragma once
// \brief The real-time mixer: the current SoundScene's sources as HRIR-convolved voices, in the
// continuous or the scanning encoding, with alerts pre-empting the rest and a duck gain for
// prompts. Constructed (and allocating) off the real-time thread; set_scene() and render() never
// allocate and never lock.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "sov/audio/audio_config.h"
#include "sov/audio/sound_scene.h"

namespace sov::audio {

class Voice;
struct Wavetable;

class SceneRenderer {
 public:
  explicit SceneRenderer(const AudioConfig& config);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// The sources to sound from now on (voices matched by key keep their phase and crossfade).
  void set_scene(const SoundScene& scene);
  /// Writes `frames` interleaved stereo samples (overwrites out). Any length; processed in
  /// sub-blocks of at most block_frames, the scanning sphere evaluated at each sub-block start.
  void render(float* out, std::size_t frames);
  /// Gain on the scene sounds (prompts duck them); smoothed.
  void set_duck(float gain) { duck_target_ = gain; }

  std::uint64_t clock() const { return clock_; }  ///< samples rendered so far
  /// True while an alert voice sounds (it pre-empts the other sources and the prompts).
  bool alert_active() const;
  /// Radius of the scanning sphere at a sample clock, metres.
  double scan_radius_m(std::uint64_t clock) const;

 private:
  void render_block(float* out, int frames);
  Voice* find_voice(std::int64_t key);
  Voice* free_voice();

  AudioConfig config_;
  std::unique_ptr<std::array<Wavetable, kSoundKindCount>> tables_;
  static constexpr std::size_t kVoices = 2 * kMaxSceneSources;  ///< sounding + fading out
  std::unique_ptr<std::array<Voice, kVoices>> voices_;
  std::uint64_t clock_ = 0;
  float duck_target_ = 1.f;
  float duck_ = 1.f;
};

}  // namespace sov::audio

#pragma once
// One sounding source on the render thread: its oscillator, its smoothed envelope and its HRIR
// convolution, with a crossfade from the previous HRIR to the new one across one block.
// Everything is preallocated; nothing here allocates or locks.

#include <array>
#include <cstddef>
#include <cstdint>

#include "sov/audio/audio_config.h"
#include "sov/audio/hrtf.h"
#include "sov/audio/sound_scene.h"
#include "wavetable.h"

namespace sov::audio {

inline constexpr int kMaxBlockFrames = 1024;

class Voice {
 public:
  bool active() const { return active_; }
  std::int64_t key() const { return key_; }

  /// Starts the voice silent and fades it in (no click).
  void start(const SoundSource& s, const HrirPair& h, const Wavetable* table, const Timbre* timbre);
  /// New parameters for a sounding voice; a changed HRIR is crossfaded over xfade_frames.
  void update(const SoundSource& s, const HrirPair& h, int xfade_frames);
  /// Fades out and frees itself once silent.
  void release() { target_on_ = false; }

  const SoundSource& source() const { return source_; }

  /// Adds `frames` samples of this voice to out (interleaved stereo). gate: 0/1 from the caller
  /// (scanning sphere, alert pre-emption), applied through the smoothed envelope.
  void render(float* out, int frames, double sample_rate, float gate, std::uint64_t clock);

 private:
  float next_dry(double sample_rate, std::uint64_t clock);

  bool active_ = false;
  bool target_on_ = false;
  std::int64_t key_ = 0;
  SoundSource source_;
  const Wavetable* table_ = nullptr;
  const Timbre* timbre_ = nullptr;
  double phase_ = 0;
  std::uint64_t age_ = 0;  ///< samples since start(): pulses begin 'on' when a source appears
  std::uint32_t noise_ = 0x9e3779b9u;
  float env_ = 0;
  HrirPair hrir_;
  HrirPair old_hrir_;
  int xfade_total_ = 0;
  int xfade_left_ = 0;
  /// dry mono signal: taps-1 samples of history, then the block
  std::array<float, kMaxHrirTaps + kMaxBlockFrames> dry_{};
  std::array<float, kMaxBlockFrames> wet_l_{}, wet_r_{}, old_l_{}, old_r_{};
};

}  // namespace sov::audio

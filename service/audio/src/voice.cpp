#include "voice.h"

#include <algorithm>
#include <cmath>

namespace sov::audio {

namespace {

// Envelope one-pole: ~2 ms to settle at 48 kHz, short enough for pulses, long enough for no clicks.
constexpr float kEnvCoef = 0.01f;
constexpr float kSilent = 1e-5f;

/// out[n] += sum_k h[k] * x[n - k], x with taps-1 samples of history before index taps-1.
void convolve(const float* h, int taps, const float* x_hist, int frames, float* y) {
  std::fill(y, y + frames, 0.f);
  for (int k = 0; k < taps; ++k) {
    const float hk = h[k];
    const float* x = x_hist + (taps - 1) - k;
    for (int n = 0; n < frames; ++n) y[n] += hk * x[n];  // contiguous: vectorises
  }
}

}  // namespace

void Voice::start(const SoundSource& s, const HrirPair& h, const Wavetable* table, const Timbre* timbre) {
  active_ = true;
  target_on_ = true;
  key_ = s.key;
  source_ = s;
  table_ = table;
  timbre_ = timbre;
  phase_ = 0;
  age_ = 0;
  env_ = 0;
  hrir_ = h;
  xfade_left_ = 0;
  dry_.fill(0.f);
}

void Voice::update(const SoundSource& s, const HrirPair& h, int xfade_frames) {
  source_ = s;
  target_on_ = true;
  const bool same = std::equal(h.left.begin(), h.left.begin() + h.taps, hrir_.left.begin()) &&
                    std::equal(h.right.begin(), h.right.begin() + h.taps, hrir_.right.begin());
  if (same) return;
  // Crossfade from what is heard now (mid-crossfade: the newer filter) to the new one.
  old_hrir_ = hrir_;
  hrir_ = h;
  xfade_total_ = std::max(1, xfade_frames);
  xfade_left_ = xfade_total_;
}

float Voice::next_dry(double sample_rate, std::uint64_t clock) {
  const Timbre& t = *timbre_;
  const double time_s = static_cast<double>(clock) / sample_rate;
  double f = t.base_hz;
  if (t.alt_hz > 0 && std::fmod(time_s * 4.0, 1.0) >= 0.5) f = t.alt_hz;  // two tones, 4 Hz
  if (t.vibrato_hz > 0) f *= 1.0 + 0.03 * std::sin(2.0 * M_PI * t.vibrato_hz * time_s);
  phase_ += f / sample_rate;
  phase_ -= std::floor(phase_);
  noise_ ^= noise_ << 13;
  noise_ ^= noise_ >> 17;
  noise_ ^= noise_ << 5;
  const float white = static_cast<float>(noise_) * (2.0f / 4294967296.0f) - 1.0f;
  const auto noise_share = static_cast<float>(t.noise);
  return (1.0f - noise_share) * table_->at(phase_) + noise_share * white;
}

void Voice::render(float* out, int frames, double sample_rate, float gate, std::uint64_t clock) {
  if (!active_) return;
  const int taps = hrir_.taps;
  float* x = dry_.data() + (taps - 1);
  const auto gain = static_cast<float>(source_.gain);
  for (int n = 0; n < frames; ++n) {
    const std::uint64_t c = clock + static_cast<std::uint64_t>(n);
    bool on = target_on_ && gate > 0.5f;
    if (on && source_.pulse_hz > 0) {
      on = std::fmod(static_cast<double>(age_) / sample_rate * source_.pulse_hz, 1.0) < 0.5;
    }
    ++age_;
    env_ += kEnvCoef * ((on ? gain : 0.f) - env_);
    x[n] = env_ * next_dry(sample_rate, c);
  }
  convolve(hrir_.left.data(), taps, dry_.data(), frames, wet_l_.data());
  convolve(hrir_.right.data(), taps, dry_.data(), frames, wet_r_.data());
  if (xfade_left_ > 0) {
    convolve(old_hrir_.left.data(), taps, dry_.data(), frames, old_l_.data());
    convolve(old_hrir_.right.data(), taps, dry_.data(), frames, old_r_.data());
    for (int n = 0; n < frames; ++n) {
      const int done = xfade_total_ - std::max(0, xfade_left_ - n);
      const float g = static_cast<float>(done) / static_cast<float>(xfade_total_);
      wet_l_[n] = g * wet_l_[n] + (1.f - g) * old_l_[n];
      wet_r_[n] = g * wet_r_[n] + (1.f - g) * old_r_[n];
    }
    xfade_left_ = std::max(0, xfade_left_ - frames);
  }
  for (int n = 0; n < frames; ++n) {
    out[2 * n] += wet_l_[n];
    out[2 * n + 1] += wet_r_[n];
  }
  // Keep the last taps-1 dry samples as the next block's history.
  std::copy(dry_.begin() + frames, dry_.begin() + frames + (taps - 1), dry_.begin());
  if (!target_on_ && env_ < kSilent) active_ = false;
}

}  // namespace sov::audio

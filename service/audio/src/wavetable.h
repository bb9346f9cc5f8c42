#pragma once
// One period of a timbre's harmonic series, read with linear interpolation (no sin() per sample).

#include <array>
#include <cmath>
#include <cstddef>

#include "sov/audio/audio_config.h"

namespace sov::audio {

inline constexpr std::size_t kWavetableSize = 2048;

struct Wavetable {
  std::array<float, kWavetableSize + 1> v{};  ///< v[N] = v[0] for interpolation

  static Wavetable of(const Timbre& t) {
    Wavetable w;
    double peak = 0;
    for (std::size_t i = 0; i < kWavetableSize; ++i) {
      double s = 0;
      const double x = 2.0 * M_PI * static_cast<double>(i) / kWavetableSize;
      for (int k = 1; k <= std::max(1, t.harmonics); ++k) s += std::sin(k * x) / k;
      w.v[i] = static_cast<float>(s);
      peak = std::max(peak, std::abs(s));
    }
    for (std::size_t i = 0; i < kWavetableSize; ++i) w.v[i] = static_cast<float>(w.v[i] / peak);
    w.v[kWavetableSize] = w.v[0];
    return w;
  }

  /// phase in [0, 1)
  float at(double phase) const {
    const double x = phase * kWavetableSize;
    const auto i = static_cast<std::size_t>(x);
    const float f = static_cast<float>(x - static_cast<double>(i));
    return v[i] + f * (v[i + 1] - v[i]);
  }
};

}  // namespace sov::audio

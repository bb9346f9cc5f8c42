#include "texture.h"

#include <cmath>

#include "rng.h"

namespace sov::sim {
namespace {

constexpr int kMaxOctaves = 6;
constexpr double kAmplitudeRatio = 0.55;

inline float lattice(std::int32_t ix, std::int32_t iy, std::uint32_t seed) {
  return static_cast<float>(hash2(ix, iy, seed) >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

inline float quintic(float t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

/// floor() without a libm call (baseline x86-64 has no rounding instruction).
inline std::int32_t fast_floor(double x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - (x < i ? 1 : 0);
}

inline float noise(double x, double y, std::uint32_t seed) {
  const std::int32_t ix = fast_floor(x), iy = fast_floor(y);
  const float tx = quintic(static_cast<float>(x - ix)), ty = quintic(static_cast<float>(y - iy));
  const float a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const float c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
  return top + (bottom - top) * ty;
}

/// 0 below 3 px of wavelength, 1 above 6 px, smooth in between.
inline double fade(double wavelength_px) {
  const double t = wavelength_px <= 3.0 ? 0.0 : (wavelength_px >= 6.0 ? 1.0 : (wavelength_px - 3.0) / 3.0);
  return t * t * (3.0 - 2.0 * t);
}

constexpr double octave_norm() {
  double n = 0, a = 1;
  for (int i = 0; i < kMaxOctaves; ++i) n += a, a *= kAmplitudeRatio;
  return n;
}

}  // namespace

float value_noise(double x, double y, std::uint32_t seed) {
  return noise(x, y, seed);
}

float fractal_noise(double x, double y, std::uint32_t seed, double base_wavelength_m, double footprint_m) {
  double sum = 0, amplitude = 1, wavelength = base_wavelength_m;
  const double inv_footprint = 1.0 / footprint_m;
  for (int i = 0; i < kMaxOctaves; ++i) {
    const double f = fade(wavelength * inv_footprint);
    if (f <= 0) break;  // finer octaves are below 3 px too
    const double inv = 1.0 / wavelength;
    sum += amplitude * f * noise(x * inv, y * inv, seed + 0x9e37u * static_cast<std::uint32_t>(i));
    amplitude *= kAmplitudeRatio;
    wavelength *= 0.5;
  }
  return static_cast<float>(sum * (1.0 / octave_norm()));
}

}  // namespace sov::sim

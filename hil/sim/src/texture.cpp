#include "texture.h"

#include <cmath>

#include "rng.h"

namespace sov::sim {
namespace {

constexpr int kMaxOctaves = 7;
constexpr double kAmplitudeRatio = 0.55;

inline float lattice(std::int32_t ix, std::int32_t iy, std::uint32_t seed) {
  return static_cast<float>(hash2(ix, iy, seed) >> 8) * (2.0f / 16777216.0f) - 1.0f;
}

inline float quintic(float t) {
  return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f);
}

inline double smoothstep(double e0, double e1, double x) {
  const double t = x <= e0 ? 0.0 : (x >= e1 ? 1.0 : (x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

float value_noise(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
  const float tx = quintic(static_cast<float>(x - fx)), ty = quintic(static_cast<float>(y - fy));
  const float a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const float c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
  return top + (bottom - top) * ty;
}

float fractal_noise(double x, double y, std::uint32_t seed, double base_wavelength_m, double footprint_m) {
  double sum = 0, norm = 0, amplitude = 1, wavelength = base_wavelength_m;
  for (int i = 0; i < kMaxOctaves; ++i) {
    norm += amplitude;
    const double fade = smoothstep(2.0, 4.0, wavelength / footprint_m);
    if (fade > 0) {
      const double inv = 1.0 / wavelength;
      sum += amplitude * fade * value_noise(x * inv, y * inv, seed + 0x9e37u * static_cast<std::uint32_t>(i));
    }
    amplitude *= kAmplitudeRatio;
    wavelength *= 0.5;
  }
  return static_cast<float>(sum / norm);
}

}  // namespace sov::sim

#pragma once
// Procedural, non-repetitive surface texture: hash-based value noise on 2-D coordinates taken from
// the 3-D surface point, summed over octaves, each octave faded out before its wavelength drops
// under 6 pixels of footprint (gone at 3), so it does not alias.

#include <cstdint>

namespace sov::sim {

/// Smooth value noise in [-1, 1] with unit lattice spacing.
float value_noise(double x, double y, std::uint32_t seed);

/// Band-limited fractal noise in [-1, 1]: octaves of wavelength base_wavelength_m / 2^i, amplitude
/// 0.55^i, faded by the pixel footprint (metres a pixel covers on the surface).
float fractal_noise(double x, double y, std::uint32_t seed, double base_wavelength_m, double footprint_m);

}  // namespace sov::sim

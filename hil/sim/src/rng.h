#pragma once
// Deterministic hashing and random numbers, identical on every platform (no std distributions,
// whose output the standard leaves to the library).

#include <cmath>
#include <cstdint>

namespace sov::sim {

/// splitmix64 finaliser: a good 64-bit mix.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// 32-bit hash of a 2-D lattice point and a seed (murmur3 finaliser).
inline std::uint32_t hash2(std::int32_t ix, std::int32_t iy, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(ix) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(iy) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

/// A small deterministic generator (splitmix64 sequence).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(mix64(seed)) {}
  std::uint64_t next() { return mix64(state_ += 0x9e3779b97f4a7c15ULL); }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool coin() { return (next() >> 63) != 0; }
  double sign() { return coin() ? 1.0 : -1.0; }
  /// Standard normal (Box-Muller).
  double gaussian() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace sov::sim

// The project's seeded random numbers, with a pinned sampler: mt19937_64's output is fixed by the standard,
// std::uniform_real_distribution and std::normal_distribution are not, so the conversions are ours and the
// same seed gives the same world, noise and simulated pilot everywhere (world points, textures, sensor noise,
// the safety suite's encounters, the human-operator model, the tests).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/units.hpp"

namespace pav::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one engine output.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal by Box-Muller, both outputs used in turn.
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

/// Mixes a seed and an index into one seed (splitmix64's finaliser), so neighbouring indices (participants,
/// encounters) get unrelated streams.
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace pav::core

// The project's seeded random numbers, with a pinned sampler: mt19937_64's
// output is fixed by the standard, std::uniform_real_distribution and
// std::normal_distribution are not, so the conversions are ours and the same
// seed gives the same world, noise and simulated pilot everywhere. Used by
// input/ (operator remnant) and, as trainer::Rng, by trainer/ (world points,
// textures, depth noise) and the tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace pav::input {

class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) : engine_(seed) {}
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
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

/// Mixes a study seed and a participant index into one seed (splitmix64's finaliser), so neighbouring
/// participants get unrelated streams.
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A participant's own seed: mixSeed of the seed source and the FNV-1a hash of the participant's id, so the
/// same person keeps the same stream whatever the order of the script's list (docs/input.md).
inline std::uint64_t participantSeed(std::uint64_t seed, const std::string& id) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64
  for (unsigned char c : id) h = (h ^ c) * 0x100000001b3ull;
  return mixSeed(seed, h);
}

}  // namespace pav::input

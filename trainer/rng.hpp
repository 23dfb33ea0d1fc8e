// A seeded engine with a pinned sampler. std::uniform_real_distribution
// differs between standard libraries; this conversion does not, so the same
// seed gives the same world everywhere.
#pragma once

#include <cstdint>
#include <random>

namespace pav::trainer {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of mt19937_64 (whose output the standard fixes).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pav::trainer

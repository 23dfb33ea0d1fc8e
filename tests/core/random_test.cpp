#include "core/random.hpp"

#include <catch2/catch.hpp>

TEST_CASE("Rng: the pinned sampler gives the same numbers for the same seed, in range", "[unit]") {
  pav::core::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double u = a.uniform();
    CHECK(u == b.uniform());
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
    differs = differs || u != c.uniform();
    const double w = a.uniform(2.0, 3.0);
    CHECK(w == b.uniform(2.0, 3.0));
    CHECK((w >= 2.0 && w < 3.0));
    CHECK(a.normal() == b.normal());
  }
  CHECK(differs);
}

TEST_CASE("mixSeed: splitmix64's finaliser, neighbouring indices far apart", "[unit]") {
  // z = seed + golden * (index + 1), then the finaliser: pinned, so recorded seeds stay valid.
  CHECK(pav::core::mixSeed(0, 0) == 0xe220a8397b1dcdafull);
  CHECK(pav::core::mixSeed(1, 0) != pav::core::mixSeed(1, 1));
}

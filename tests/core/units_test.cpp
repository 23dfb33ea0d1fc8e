#include "core/units.hpp"

#include <catch2/catch.hpp>
#include <cmath>

TEST_CASE("degToRad and radToDeg are the expressions they name, bit for bit", "[unit]") {
  using pav::core::kPi;
  CHECK(kPi == M_PI);
  for (const double x : {0.0, 1.0, 20.0, 37.3, 90.0, -15.0, 98.0, 359.99, 1e-9}) {
    CHECK(pav::core::degToRad(x) == x * M_PI / 180.0);
    CHECK(pav::core::radToDeg(x) == x * 180.0 / M_PI);
  }
  CHECK(pav::core::kDegPerRad == 180.0 / M_PI);
  CHECK(pav::core::kRadPerDeg == M_PI / 180.0);
}

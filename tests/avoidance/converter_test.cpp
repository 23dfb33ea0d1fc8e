#include "avoidance/converter.hpp"

#include <catch2/catch.hpp>
#include <limits>

using Eigen::Vector3d;
using pav::avoidance::convert;
using pav::avoidance::ConverterParams;

TEST_CASE("eq 14: K = u_max / F_max, capped at F_max", "[unit]") {
  ConverterParams p;
  p.f_max = Vector3d(10, 10, 10);
  p.u_max = Vector3d(0.5, 0.4, 50.0);
  SECTION("linear inside the cap, with the documented signs") {
    const auto c = convert(p, Vector3d(-5.0, 2.0, 1.0));
    CHECK(c.pitch == Approx(-0.25));  // a force toward -x pitches the nose up: the vehicle slows
    CHECK(c.roll == Approx(-0.08));   // a force toward +y (left) rolls left
    CHECK(c.thrust == Approx(5.0));
  }
  SECTION("saturates at u_max") {
    const auto c = convert(p, Vector3d(-1e6, 30.0, -11.0));
    CHECK(c.pitch == Approx(-0.5));
    CHECK(c.roll == Approx(-0.4));
    CHECK(c.thrust == Approx(-50.0));
    CHECK(c.force_capped_B.isApprox(Vector3d(-10, 10, -10)));
  }
}

TEST_CASE("dead-band zeroes small corrections", "[unit]") {
  ConverterParams p;
  p.u_max = Vector3d(1, 1, 1);
  p.deadband = 0.1;  // the experiments' lower bound
  auto c = convert(p, Vector3d(0.9, -0.5, 0.99));
  CHECK(c.pitch == 0.0);
  CHECK(c.roll == 0.0);
  CHECK(c.thrust == 0.0);
  c = convert(p, Vector3d(1.0, -2.0, -3.0));
  CHECK(c.pitch == Approx(0.1));
  CHECK(c.roll == Approx(0.2));
  CHECK(c.thrust == Approx(-0.3));
}

TEST_CASE("authority limit caps the correction at a fraction of the pilot's range", "[unit]") {
  ConverterParams p;
  p.authority_fraction = 0.25;
  p.pilot_range = Vector3d(0.8, 0.8, 80.0);
  const auto c = convert(p, Vector3d(-10, -10, 10));
  CHECK(c.pitch == Approx(-0.2));
  CHECK(c.roll == Approx(0.2));
  CHECK(c.thrust == Approx(20.0));
  p.authority_fraction = 0.0;  // off: the paper's full u_max
  CHECK(convert(p, Vector3d(-10, 0, 0)).pitch == Approx(-p.u_max.x()));
}

TEST_CASE("a non-finite force gives no correction", "[unit]") {
  const auto c = convert(ConverterParams{}, Vector3d(std::numeric_limits<double>::quiet_NaN(), 1, 1));
  CHECK(c.pitch == 0.0);
  CHECK(c.roll == 0.0);
  CHECK(c.thrust == 0.0);
}

TEST_CASE("converter parameters are validated with the field's name", "[unit]") {
  ConverterParams p;
  p.f_max.y() = 0.0;
  REQUIRE_THROWS_WITH(pav::avoidance::validate(p), Catch::Contains("f_max[1]"));
  p = ConverterParams{};
  p.authority_fraction = 2.0;
  REQUIRE_THROWS_WITH(pav::avoidance::validate(p), Catch::Contains("authority_fraction"));
}

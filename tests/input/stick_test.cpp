#include "input/stick.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/random.hpp"
#include "input/cruise_pilot.hpp"

using namespace pav::input;

TEST_CASE("calibration: rest to 0, stops to +-1, each side scaled on its own, clamped", "[unit]") {
  const AxisCalibration c{-0.8, 0.1, 0.9};
  CHECK(calibrate(0.1, c) == 0.0);
  CHECK(calibrate(0.9, c) == Approx(1.0));
  CHECK(calibrate(-0.8, c) == Approx(-1.0));
  CHECK(calibrate(0.5, c) == Approx(0.5));         // 0.4 of 0.8 above the rest
  CHECK(calibrate(-0.35, c) == Approx(-0.5));      // 0.45 of 0.9 below it
  CHECK(calibrate(1.0, c) == 1.0);                 // past the learned stop
  CHECK(calibrate(NAN, c) == Approx(-0.1 / 0.9));  // a NaN axis reads as 0 raw
}

TEST_CASE("radial deadzone: nothing inside, rescaled outside along the same direction, continuous",
          "[unit]") {
  const double dz = 0.1;
  CHECK(radialDeadzone(0.07, 0.07, dz) == std::array<double, 2>{0.0, 0.0});  // |r| = 0.099
  const auto a = radialDeadzone(0.5, 0.0, dz);
  CHECK(a[0] == Approx(0.4 / 0.9));
  CHECK(a[1] == 0.0);
  const auto b = radialDeadzone(0.3, 0.4, dz);  // r = 0.5, direction kept
  CHECK(b[0] / b[1] == Approx(0.75));
  CHECK(std::hypot(b[0], b[1]) == Approx(0.4 / 0.9));
  const auto edge = radialDeadzone(dz + 1e-9, 0.0, dz);  // no jump at the edge
  CHECK(edge[0] < 1e-8);
  CHECK(radialDeadzone(1.0, 0.0, dz)[0] == Approx(1.0));
  const auto corner = radialDeadzone(1.0, -1.0, dz);  // a square gate's corner stays full on both axes
  CHECK(corner[0] == 1.0);
  CHECK(corner[1] == -1.0);
  // Radial, not axial: a diagonal just outside the circle passes, though each axis is inside dz on its own.
  const auto diag = radialDeadzone(0.08, 0.08, dz);
  CHECK(diag[0] > 0.0);
  CHECK(diag[1] > 0.0);
}

TEST_CASE("expo: identity at 0, slope 1 - e at the centre, full at the stops, monotone", "[unit]") {
  CHECK(expo(0.37, 0.0) == 0.37);
  for (double e : {0.0, 0.3, 0.7, 1.0}) {
    CHECK(expo(1.0, e) == Approx(1.0));
    CHECK(expo(-1.0, e) == Approx(-1.0));
    CHECK(expo(1e-6, e) / 1e-6 == Approx(1.0 - e).margin(1e-9));
    double last = -2.0;
    for (int i = -100; i <= 100; ++i) {
      const double y = expo(i / 100.0, e);
      REQUIRE(y >= last);
      last = y;
    }
  }
  CHECK(expo(0.5, 0.3) == Approx(0.7 * 0.5 + 0.3 * 0.125));
}

TEST_CASE("default mode-2 shaping: forward is +pitch and +throttle, centred throttle is hover", "[unit]") {
  const StickShaping s;
  const pav::vehicle::CommandLimits lim;
  const double hover = 4.0 * 9.80665;
  const auto rest = shapeCommand({0, 0, 0, 0}, s, lim, hover);
  CHECK(rest.roll_rad == 0.0);
  CHECK(rest.pitch_rad == 0.0);
  CHECK(rest.yaw_rate_radps == 0.0);
  CHECK(rest.thrust_n == hover);
  // SDL's Y axes read -1 pushed forward.
  const auto fwd = shapeCommand({1.0, -1.0, -1.0, -1.0}, s, lim, hover);
  CHECK(fwd.roll_rad == Approx(lim.max_tilt_rad));
  CHECK(fwd.pitch_rad == Approx(lim.max_tilt_rad));
  CHECK(fwd.yaw_rate_radps == Approx(-lim.max_yaw_rate_radps));
  CHECK(fwd.thrust_n == Approx(lim.max_thrust_n));
  CHECK(shapeCommand({0, 0, 0, 1.0}, s, lim, hover).thrust_n == Approx(0.0).margin(1e-12));
  // Half stick on pitch: deadzone then expo, exactly.
  const double x = (0.5 - s.deadzone) / (1.0 - s.deadzone);
  CHECK(shapeCommand({0, -0.5, 0, 0}, s, lim, hover).pitch_rad ==
        Approx(expo(x, s.expo[kPitch]) * lim.max_tilt_rad));
  // The centred throttle is piecewise linear around hover, whatever the thrust margin.
  pav::vehicle::CommandLimits big = lim;
  big.max_thrust_n = 3.0 * hover;
  StickShaping lin = s;
  lin.deadzone = 0.0;
  lin.expo = {0, 0, 0, 0};
  CHECK(shapeCommand({0, 0, 0, -0.5}, lin, big, hover).thrust_n == Approx(2.0 * hover));
  CHECK(shapeCommand({0, 0, 0, 0.5}, lin, big, hover).thrust_n == Approx(0.5 * hover));
  // An own tilt limit below the vehicle's.
  lin.max_tilt_rad = 0.3;
  CHECK(shapeCommand({1.0, 0, 0, 0}, lin, lim, hover).roll_rad == Approx(0.3));
}

TEST_CASE("the linear shaping inverts normalised(): scripted raw axes replay to the same command", "[unit]") {
  const pav::vehicle::CommandLimits lim;
  pav::core::Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const pav::vehicle::Command c{rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-3, 3),
                                  rng.uniform(0, lim.max_thrust_n)};
    const auto back = shapeCommand(normalised(c, lim), StickShaping::linear(), lim, 39.2);
    REQUIRE(back.roll_rad == Approx(c.roll_rad).margin(1e-12));
    REQUIRE(back.pitch_rad == Approx(c.pitch_rad).margin(1e-12));
    REQUIRE(back.yaw_rate_radps == Approx(c.yaw_rate_radps).margin(1e-12));
    REQUIRE(back.thrust_n == Approx(c.thrust_n).margin(1e-9));
  }
}

TEST_CASE("absolute throttle: a lever, no deadzone on it", "[unit]") {
  StickShaping s;
  s.throttle = ThrottleMode::kAbsolute;
  s.invert[kThrottle] = false;
  const pav::vehicle::CommandLimits lim;
  CHECK(shapeCommand({0, 0, 0, -1.0}, s, lim, 39.2).thrust_n == Approx(0.0).margin(1e-12));
  CHECK(shapeCommand({0, 0, 0, 1.0}, s, lim, 39.2).thrust_n == Approx(lim.max_thrust_n));
  CHECK(shapeAxes({0, 0, 0, 0.02}, s)[kThrottle] == Approx(0.02));  // inside the deadzone: still counts
  CHECK(shapeAxes({0, 0, 0.02, 0.5}, s)[kYaw] == 0.0);              // the yaw axis keeps its own
}

TEST_CASE("calibrator: learns rest and stops, and refuses a stick that never moved is refused", "[unit]") {
  Calibrator cal;
  cal.setRest({0.05, -0.02, 0.0, 0.1});
  for (double a = 0; a < 6.3; a += 0.1) {
    cal.observe(
        {0.05 + 0.9 * std::cos(a), -0.02 + 0.95 * std::sin(a), 0.8 * std::cos(a), 0.1 + 0.85 * std::sin(a)});
  }
  const auto c = cal.result();
  CHECK(c[kRoll].centre == 0.05);
  CHECK(c[kRoll].max == Approx(0.95));
  CHECK(c[kRoll].min == Approx(-0.85).margin(1e-3));
  CHECK(c[kThrottle].max == Approx(0.95).margin(1e-3));
  StickShaping s = StickShaping::linear();
  s.calibration = c;
  CHECK(shapeAxes({0.05, -0.02, 0.0, 0.1}, s) == std::array<double, 4>{0, 0, 0, 0});  // rest reads centred
  Calibrator lazy;
  lazy.setRest({0, 0, 0, 0});
  lazy.observe({1, 1, 1, 0.1});
  lazy.observe({-1, -1, -1, -0.1});
  CHECK_THROWS_WITH(lazy.result(), Catch::Contains("calibration.throttle"));
  CHECK_THROWS_WITH(Calibrator().result(), Catch::Contains("rest"));
}

TEST_CASE("shaping validation names the field and value", "[unit]") {
  StickShaping s;
  s.expo[kYaw] = 1.5;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("expo.yaw = 1.5"));
  s = {};
  s.deadzone = 0.9;
  CHECK_THROWS_WITH(validate(s), Catch::Contains("deadzone = 0.9"));
  s = {};
  s.calibration[kPitch] = {0.2, 0.1, 1.0};
  CHECK_THROWS_WITH(validate(s), Catch::Contains("calibration.pitch"));
  s = {};
  s.sticks = {{{kRoll, kRoll}, {kYaw, kThrottle}}};
  CHECK_THROWS_WITH(validate(s), Catch::Contains("sticks"));
}

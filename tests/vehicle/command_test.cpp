#include "vehicle/command.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using pav::vehicle::clampCommand;
using pav::vehicle::Command;
using pav::vehicle::CommandLimits;
using pav::vehicle::sumCommands;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

CommandLimits testLimits() {
  CommandLimits l;
  l.max_tilt_rad = 0.5;
  l.max_yaw_rate_radps = 2.0;
  l.max_thrust_n = 80.0;
  return l;
}
}  // namespace

TEST_CASE("clampCommand leaves an in-range command unchanged", "[unit]") {
  const Command c{0.1, -0.2, 1.5, 40.0};
  const Command out = clampCommand(c, testLimits());
  CHECK(out.roll_rad == 0.1);
  CHECK(out.pitch_rad == -0.2);
  CHECK(out.yaw_rate_radps == 1.5);
  CHECK(out.thrust_n == 40.0);
}

TEST_CASE("clampCommand clamps each channel to its own limit", "[unit]") {
  const CommandLimits l = testLimits();
  const Command high = clampCommand(Command{1.0, 2.0, 5.0, 200.0}, l);
  CHECK(high.roll_rad == l.max_tilt_rad);
  CHECK(high.pitch_rad == l.max_tilt_rad);
  CHECK(high.yaw_rate_radps == l.max_yaw_rate_radps);
  CHECK(high.thrust_n == l.max_thrust_n);

  const Command low = clampCommand(Command{-1.0, -2.0, -5.0, -3.0}, l);
  CHECK(low.roll_rad == -l.max_tilt_rad);
  CHECK(low.pitch_rad == -l.max_tilt_rad);
  CHECK(low.yaw_rate_radps == -l.max_yaw_rate_radps);
  CHECK(low.thrust_n == 0.0);  // rotors cannot push down
}

TEST_CASE("clampCommand maps NaN channels to 0 and infinities to the limits", "[unit]") {
  const CommandLimits l = testLimits();
  const Command nan = clampCommand(Command{kNan, kNan, kNan, kNan}, l);
  CHECK(nan.roll_rad == 0.0);
  CHECK(nan.pitch_rad == 0.0);
  CHECK(nan.yaw_rate_radps == 0.0);
  CHECK(nan.thrust_n == 0.0);

  // One bad channel does not disturb the others.
  const Command mixed = clampCommand(Command{0.2, kNan, -0.3, 30.0}, l);
  CHECK(mixed.roll_rad == 0.2);
  CHECK(mixed.pitch_rad == 0.0);
  CHECK(mixed.yaw_rate_radps == -0.3);
  CHECK(mixed.thrust_n == 30.0);

  const Command inf = clampCommand(Command{kInf, -kInf, kInf, kInf}, l);
  CHECK(inf.roll_rad == l.max_tilt_rad);
  CHECK(inf.pitch_rad == -l.max_tilt_rad);
  CHECK(inf.yaw_rate_radps == l.max_yaw_rate_radps);
  CHECK(inf.thrust_n == l.max_thrust_n);
}

TEST_CASE("clampCommand default limits are the paper's 45 deg and 2 m g", "[unit]") {
  const CommandLimits l;
  CHECK(l.max_tilt_rad == Approx(std::atan(1.0)));
  CHECK(l.max_thrust_n == Approx(2.0 * 4.0 * 9.80665).epsilon(1e-4));
}

TEST_CASE("sumCommands adds per channel, then clamps", "[unit]") {
  const CommandLimits l = testLimits();
  const Command pilot{0.1, 0.2, 0.5, 39.0};
  const Command avoid{-0.3, 0.1, 0.25, 1.0};
  const Command s = sumCommands(pilot, avoid, l);
  // Sums of short binary fractions; Approx only guards the last ulp.
  CHECK(s.roll_rad == Approx(-0.2));
  CHECK(s.pitch_rad == Approx(0.3));
  CHECK(s.yaw_rate_radps == Approx(0.75));
  CHECK(s.thrust_n == Approx(40.0));

  const Command over = sumCommands(Command{0.4, -0.4, 1.5, 70.0}, Command{0.4, -0.4, 1.5, 70.0}, l);
  CHECK(over.roll_rad == l.max_tilt_rad);
  CHECK(over.pitch_rad == -l.max_tilt_rad);
  CHECK(over.yaw_rate_radps == l.max_yaw_rate_radps);
  CHECK(over.thrust_n == l.max_thrust_n);

  // Avoidance can take thrust down but never below zero.
  const Command under = sumCommands(Command{0.0, 0.0, 0.0, 10.0}, Command{0.0, 0.0, 0.0, -50.0}, l);
  CHECK(under.thrust_n == 0.0);
}

TEST_CASE("sumCommands treats a NaN input channel as no contribution", "[unit]") {
  const CommandLimits l = testLimits();
  const Command pilot{0.1, 0.2, 0.5, 39.0};
  // A failed avoidance channel is a zero correction: the pilot's value stands.
  const Command s = sumCommands(pilot, Command{kNan, kNan, kNan, kNan}, l);
  CHECK(s.roll_rad == 0.1);
  CHECK(s.pitch_rad == 0.2);
  CHECK(s.yaw_rate_radps == 0.5);
  CHECK(s.thrust_n == 39.0);

  const Command p = sumCommands(Command{kNan, 0.0, 0.0, 39.0}, Command{0.1, 0.0, 0.0, 0.0}, l);
  CHECK(p.roll_rad == 0.1);

  // inf - inf is NaN after the sum, which the clamp turns into 0.
  const Command cancel = sumCommands(Command{kInf, 0.0, 0.0, 39.0}, Command{-kInf, 0.0, 0.0, 0.0}, l);
  CHECK(cancel.roll_rad == 0.0);
}

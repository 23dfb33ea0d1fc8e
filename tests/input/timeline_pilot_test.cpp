#include "input/timeline_pilot.hpp"

#include <catch2/catch.hpp>

#include "fly.hpp"

using namespace pav::input;

namespace {

TimelineParams threeKeys(Interpolation how) {
  TimelineParams p;
  p.interpolation = how;
  p.keyframes = {{0.0, {0.0, 0.0, 0.0, 39.0}}, {2.0, {0.2, -0.1, 0.5, 45.0}}, {4.0, {0.0, 0.0, 0.0, 39.0}}};
  return p;
}

}  // namespace

TEST_CASE("timeline interpolation at and between keyframes", "[unit]") {
  const auto lin = threeKeys(Interpolation::kLinear);
  for (const auto& k : lin.keyframes) CHECK(interpolate(lin, k.t_s) == k.values);  // exact at each keyframe
  CHECK(interpolate(lin, 1.0)[0] == Approx(0.1));
  CHECK(interpolate(lin, 1.0)[3] == Approx(42.0));
  CHECK(interpolate(lin, 3.5)[1] == Approx(-0.025));
  CHECK(interpolate(lin, -1.0) == lin.keyframes.front().values);  // before the first: the first
  CHECK(interpolate(lin, 99.0) == lin.keyframes.back().values);   // after the last: the last

  const auto step = threeKeys(Interpolation::kStep);
  CHECK(interpolate(step, 1.999)[3] == 39.0);
  CHECK(interpolate(step, 2.0)[3] == 45.0);
  CHECK(interpolate(step, 3.0)[0] == 0.2);

  const auto smooth = threeKeys(Interpolation::kSmooth);
  CHECK(interpolate(smooth, 1.0)[3] == Approx(42.0));                  // symmetric at the midpoint
  CHECK(interpolate(smooth, 0.5)[3] == Approx(39.0 + 6.0 * 0.15625));  // smoothstep(1/4) = 5/32
  CHECK(interpolate(smooth, 2.0)[3] == 45.0);
  // Zero slope at a keyframe: a small step either side barely moves.
  CHECK(std::abs(interpolate(smooth, 2.001)[3] - 45.0) < 1e-4);
  CHECK(std::abs(interpolate(lin, 2.001)[3] - 45.0) > 2e-3);
}

TEST_CASE("timeline validation: times strictly increasing, thrust >= 0", "[unit]") {
  auto p = threeKeys(Interpolation::kLinear);
  p.keyframes[2].t_s = 2.0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("keyframes[2].t = 2"));
  p = threeKeys(Interpolation::kLinear);
  p.keyframes[1].values[3] = -1.0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("keyframes[1].thrust"));
  p.keyframes.clear();
  CHECK_THROWS(validate(p));
}

TEST_CASE("attitude timeline: the command is the interpolated keyframe", "[functional]") {
  pav::vehicle::VehicleModel model;
  TimelinePilot pilot(threeKeys(Interpolation::kLinear), model);
  const auto f = pav::test::fly(pilot, 2.0, model);
  CHECK(f.sample[200].command.roll_rad == Approx(0.1));  // t = 1 s
  CHECK(f.sample[200].command.thrust_n == Approx(42.0));
  CHECK(f.sample[200].raw[0] == Approx(0.1 / model.limits.max_tilt_rad));
}

TEST_CASE("velocity timeline: the vehicle follows the setpoints in the heading frame", "[functional]") {
  pav::vehicle::VehicleModel model;
  TimelineParams p;
  p.kind = SetpointKind::kVelocity;
  p.keyframes = {{0.0, {0.0, 0.0, 0.0, 0.0}}, {1.0, {2.0, 0.0, 0.0, 0.0}}, {6.0, {2.0, -1.0, 0.5, 0.0}}};
  TimelinePilot pilot(p, model);
  const auto f = pav::test::fly(pilot, 9.0, model);
  const auto& v = f.state.back().v_WB_W;
  CHECK(v.x() == Approx(2.0).margin(0.15));
  CHECK(v.y() == Approx(-1.0).margin(0.15));  // "left" -1: to the right, world -y at heading 0
  CHECK(v.z() == Approx(0.5).margin(0.1));
}

#include "input/autopilot.hpp"

#include <catch2/catch.hpp>

#include "fly.hpp"

using namespace pav::input;

TEST_CASE("autopilot over waypoints: passes each, arrives at the last and holds it", "[functional]") {
  pav::vehicle::VehicleModel model;
  AutopilotParams p;
  p.waypoints_W = {{6, 0, 1.5}, {6, 6, 2.5}};
  Autopilot pilot(p, model);
  const auto f = pav::test::fly(pilot, 20.0, model);
  CHECK(pilot.leg() == 1);
  CHECK((f.state.back().p_WB - p.waypoints_W[1]).norm() < 0.2);
  CHECK(f.state.back().v_WB_W.norm() < 0.1);
  double closest_first = 1e9;
  for (const auto& s : f.state) closest_first = std::min(closest_first, (s.p_WB - p.waypoints_W[0]).norm());
  CHECK(closest_first < p.acceptance_radius_m);
  // Faces the track: heading toward +y on the second leg.
  CHECK(std::abs(headingOf(f.state[f.state.size() / 2]) - M_PI / 2) < 0.3);
}

TEST_CASE("autopilot along an airway: returns to the centreline and cruises along it", "[functional]") {
  pav::vehicle::VehicleModel model;
  AutopilotParams p;
  p.mode = PathMode::kAirway;
  p.waypoints_W = {{0, 0, 1.5}, {40, 0, 1.5}};
  p.face_track = false;
  Autopilot pilot(p, model);
  const auto f = pav::test::fly(pilot, 12.0, model, {0, 2, 1.5});
  CHECK(std::abs(f.state.back().p_WB.y()) < 0.1);
  CHECK(f.state.back().v_WB_W.x() == Approx(p.speed_mps).margin(0.1));
  // Cross-track error shrinks monotonically once it starts to (no overshoot beyond 0.1 m to the other side).
  for (const auto& s : f.state) REQUIRE(s.p_WB.y() > -0.1);
}

TEST_CASE("careless pilot flies straight at the target and through it without braking", "[functional]") {
  pav::vehicle::VehicleModel model;
  CarelessParams p;
  p.target_W = {10, 0, 1.5};
  CarelessPilot pilot(p, model);
  const auto f = pav::test::fly(pilot, 8.0, model);
  CHECK(f.state.back().p_WB.x() > 14.0);
  CHECK(f.state.back().v_WB_W.x() == Approx(p.speed_mps).margin(0.15));
  for (const auto& s : f.state) REQUIRE(std::abs(s.p_WB.y()) < 1e-6);
}

TEST_CASE("path pilots validate their parameters", "[unit]") {
  AutopilotParams p;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("waypoints"));
  p.waypoints_W = {{1, 0, 1}};
  p.speed_mps = -1;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("speed = -1"));
  p.speed_mps = 1;
  p.mode = PathMode::kAirway;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("two points"));
  CarelessParams c;
  c.max_tilt_rad = 2.0;
  CHECK_THROWS_WITH(validate(c), Catch::Contains("max_tilt = 2"));
}

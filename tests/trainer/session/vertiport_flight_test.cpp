// Vertiports in a flown session: the autopilot lifts off pad A, flies to pad B and sets down on
// it; the airspace monitor's takeoff and landed events come where the geometry says, and the metrics computed
// from the frames agree with them.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "input/autopilot.hpp"
#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace ev = pav::recordings::events;

TEST_CASE("vertiports: the autopilot takes off from pad A and lands on pad B, events and metrics agree",
          "[functional]") {
  pav::recordings::Scenario sc;
  sc.obstacles.clear();
  sc.duration_s = 45.0;
  sc.initial_velocity_W.setZero();
  sc.initial_position_W = Eigen::Vector3d(0.0, 0.0, sc.vehicle.arm_radius_m);  // resting on pad A
  sc.airspace.vertiports = {{"A", Eigen::Vector3d::Zero(), Eigen::Vector2d(6, 6), 0.0},
                            {"B", Eigen::Vector3d(20, 0, 0), Eigen::Vector2d(6, 4), 90.0}};
  sc.airspace.origin = "A";
  sc.airspace.destination = "B";
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::AutopilotParams ap;
  ap.waypoints_W = {{0, 0, 5}, {20.5, 0.5, 5}, {20.5, 0.5, sc.vehicle.arm_radius_m}};
  ap.speed_mps = 1.0;
  ap.acceptance_radius_m = 0.5;
  pav::input::Autopilot pilot(ap, sc.vehicle);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  const auto s = pav::trainer::runSession(sc, world, pilot, *sensor);

  std::vector<pav::recordings::Event> pads;
  for (const auto& e : s.events)
    if (e.type == ev::kTakeoff || e.type == ev::kLanded || e.type == ev::kHardLanding) pads.push_back(e);
  REQUIRE(pads.size() == 2);
  CHECK(pads[0].type == ev::kTakeoff);
  CHECK(pads[0].detail.rfind("from A", 0) == 0);
  CHECK(pads[1].type == ev::kLanded);
  CHECK(pads[1].detail.rfind("on B", 0) == 0);
  // At the takeoff the vehicle has just risen above rest_height; at the landing it has stood on B for
  // rest_time at under rest_speed.
  const auto frameAt = [&](std::int64_t tick) {
    for (const auto& f : s.frames)
      if (f.tick == tick) return f;
    FAIL("no frame at tick " << tick);
    return s.frames.front();
  };
  const auto up = frameAt(pads[0].tick);
  CHECK(up.p_WB.z() > sc.airspace.landing.rest_height_m);
  CHECK(up.p_WB.z() < sc.airspace.landing.rest_height_m + 0.1);
  const auto down = frameAt(pads[1].tick);
  CHECK(down.p_WB.z() <= sc.airspace.landing.rest_height_m);
  CHECK(std::abs(down.p_WB.x() - 20.0) <= 3.0);
  CHECK(std::abs(down.p_WB.y()) <= 2.0);

  const auto m = pav::recordings::computeAirspaceMetrics(sc, s.frames, s.events);
  REQUIRE(m.landed_on_destination);
  CHECK(*m.landed_on_destination == 1.0);
  CHECK(m.landings == 1);
  CHECK(m.hard_landings == 0);
  CHECK(*m.takeoff_time_s == Approx(up.t_s));
  CHECK(*m.touchdown_speed_mps <= sc.airspace.landing.max_touchdown_mps);
  CHECK(*m.touchdown_speed_mps > 0.0);
  CHECK(*m.landing_offset_m == Approx((down.p_WB.head<2>() - Eigen::Vector2d(20, 0)).norm()));
  CHECK(s.summary.collisions == 0);
}

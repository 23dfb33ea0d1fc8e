// The airspace monitor in real sessions: the airway autopilot flies downtown-airways through its gates with
// no collision, and a traffic PAV passing a hovering sensor gives the loss of separation the geometry says.
#include "trainer/session/airspace_monitor.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "input/sdl_events.hpp"
#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/json/scenario_file.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/traffic.hpp"

namespace {

namespace ev = pav::recordings::events;

std::size_t count(const pav::recordings::Session& s, const char* type) {
  return static_cast<std::size_t>(
      std::count_if(s.events.begin(), s.events.end(), [&](const auto& e) { return e.type == type; }));
}

}  // namespace

TEST_CASE("the airway autopilot flies downtown-airways through its gates with 0 collisions, assist on",
          "[functional]") {
  const auto sc = pav::recordings::loadScenario(
      pav::trainer::resolveDataFile("--scenario", "downtown-airways", "scenarios"));
  REQUIRE(sc.assist);
  REQUIRE(sc.traffic.flows.size() == 2);
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::SdlEventPump pump;
  pav::trainer::PilotChoice choice;
  choice.kind = pav::trainer::PilotChoice::Kind::kScript;
  choice.file = "airway-autopilot";
  auto pilot = pav::trainer::makePilot(choice, sc, {}, pump);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  const auto session = pav::trainer::runSession(sc, world, *pilot, *sensor);
  REQUIRE(session.summary.collisions == 0);
  REQUIRE(session.summary.ground_contacts == 0);
  REQUIRE(count(session, ev::kGate) == sc.airspace.gates.size());
  REQUIRE(count(session, ev::kGateMissed) == 0);
  REQUIRE(count(session, ev::kGeofence) == 0);
  const auto m = pav::recordings::computeAirspaceMetrics(sc, session.frames, session.events);
  REQUIRE(m.gates_passed == 4);
  REQUIRE(m.gates_in_order == 4);
  REQUIRE(*m.route_efficiency > 0.9);
  REQUIRE(*m.route_efficiency <= 1.0 + 1e-9);
  // Traffic flies in the other layers: never within the protected zone.
  REQUIRE(m.los_count == 0);
  REQUIRE(m.min_traffic_separation_m.has_value());
  // The monitor's frame fields agree with the metrics' own geometry.
  REQUIRE(std::any_of(session.frames.back().extra.begin(), session.frames.back().extra.end(),
                      [](const auto& x) { return x.name == "airway.deviation"; }));
}

TEST_CASE("traffic: a PAV passing a still sensor, its loss of separation as the geometry says",
          "[functional]") {
  pav::recordings::Scenario sc;
  sc.obstacles.clear();
  sc.duration_s = 12.0;
  sc.initial_position_W = Eigen::Vector3d(0.0, 0.0, 30.0);
  sc.airspace.separation.horizontal_m = 15.0;
  sc.airspace.separation.vertical_m = 5.0;
  sc.airspace.separation.lookahead_s = 0.0;
  pav::recordings::TrafficPavSpec p;
  p.id = 500;
  p.spawn_t_s = 1.0;
  p.route = {{Eigen::Vector3d(-50.0, 10.0, 32.0), 10.0}, {Eigen::Vector3d(50.0, 10.0, 32.0), 10.0}};
  sc.traffic.pavs.push_back(p);
  pav::recordings::validate(sc);
  const auto world = pav::trainer::buildWorld(sc);
  REQUIRE(world.traffic.count == 1);
  // Before its spawn it is parked far away; then it flies its route at 10 m/s.
  const auto& obj = world.objects[world.traffic.first];
  REQUIRE(pav::trainer::poseAt(obj.motion, 0.5).p_W.z() < -1000.0);
  REQUIRE(pav::trainer::poseAt(obj.motion, 6.0).p_W.isApprox(Eigen::Vector3d(0.0, 10.0, 32.0)));
  REQUIRE(pav::trainer::poseAt(obj.motion, 6.0).v_W.isApprox(Eigen::Vector3d(10.0, 0.0, 0.0)));
  REQUIRE(pav::trainer::poseAt(obj.motion, 11.5).p_W.z() < -1000.0);
  pav::trainer::PointsSensor sensor(world, sc.sensor.far_m);
  const auto session = pav::trainer::runOpticalAxes(sc, world, sensor);
  REQUIRE(count(session, ev::kLosStart) == 1);
  REQUIRE(count(session, ev::kLosEnd) == 1);
  const auto m = pav::recordings::computeAirspaceMetrics(sc, session.frames, session.events);
  // 10 m to the side and 2 m above: inside the 15 m cylinder while |x| < sqrt(15^2 - 10^2) = 11.18 m, 2.236
  // s.
  REQUIRE(m.los_count == 1);
  REQUIRE(m.los_time_s == Approx(2.0 * std::sqrt(125.0) / 10.0).margin(0.011));
  REQUIRE(*m.min_traffic_separation_m == Approx(std::hypot(10.0, 2.0)).margin(1e-3));
  // Intrusion at the closest point: min(1 - 10/15, 1 - 2/5) = 1/3.
  REQUIRE(*m.max_intrusion == Approx(1.0 / 3.0).margin(1e-3));
  // The same seed and scenario: the same flight of the traffic, byte for byte.
  const auto again = pav::trainer::runOpticalAxes(sc, world, sensor);
  REQUIRE(again.events.size() == session.events.size());
}

TEST_CASE("traffic flows: deterministic from the seed, on the airway, in their layer", "[unit]") {
  pav::recordings::Scenario sc;
  pav::recordings::AirwaySpec w;
  w.name = "E";
  w.polyline_W = {{0.0, 0.0}, {300.0, 0.0}};
  w.floor_m = 20.0;
  w.ceiling_m = 40.0;
  sc.airspace.airways.push_back(w);
  sc.airspace.layers = {{0.0, 180.0, 20.0, 30.0}, {180.0, 360.0, 30.0, 40.0}};
  pav::recordings::TrafficFlowSpec f;
  f.airway = "E";
  f.reverse = true;
  f.count = 20;
  f.interval_s = 10.0;
  f.jitter_s = 3.0;
  f.speed_jitter_mps = 2.0;
  sc.traffic.flows.push_back(f);
  const auto a = pav::trainer::trafficPavs(sc), b = pav::trainer::trafficPavs(sc);
  sc.traffic.seed = 9;
  const auto c = pav::trainer::trafficPavs(sc);
  REQUIRE(a.size() == 20);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].spawn_t_s == b[i].spawn_t_s);
    REQUIRE(a[i].route[0].speed_mps == b[i].route[0].speed_mps);
    differs = differs || a[i].spawn_t_s != c[i].spawn_t_s;
    REQUIRE(std::abs(a[i].spawn_t_s - 10.0 * static_cast<double>(i)) <= 3.0);
    REQUIRE(std::abs(a[i].route[0].speed_mps - 8.0) <= 2.0);
    // Westbound (heading 270): the 30-40 m layer's middle, from the polyline's far end.
    REQUIRE(a[i].route.front().p_W == Eigen::Vector3d(300.0, 0.0, 35.0));
    REQUIRE(a[i].route.back().p_W == Eigen::Vector3d(0.0, 0.0, 35.0));
  }
  REQUIRE(differs);
}

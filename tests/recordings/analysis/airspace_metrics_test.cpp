// Airspace geometry and metrics on hand-built flights with known answers.
#include "recordings/analysis/airspace_metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "support/corridor.hpp"

namespace {

using pav::recordings::Frame;
using pav::recordings::Scenario;

// One east-west airway along y = 0 (two-way, 20-40 m; eastbound layer 20-30, westbound 30-40), two gates on
// it, a geofence square north of it.
Scenario corridor() {
  Scenario sc = pav::test::corridorScenario();
  sc.airspace.layers = {{0.0, 180.0, 20.0, 30.0}, {180.0, 360.0, 30.0, 40.0}};
  return sc;
}

// A straight flight at 10 m/s from a to b, frames at 100 Hz.
std::vector<Frame> line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed = 10.0) {
  std::vector<Frame> out;
  const double len = (b - a).norm();
  const int n = static_cast<int>(std::lround(len / speed * 100.0));
  for (int k = 0; k <= n; ++k) {
    Frame f;
    f.tick = 10 * k;
    f.t_s = k / 100.0;
    f.p_WB = a + (b - a) * (static_cast<double>(k) / n);
    f.v_WB_W = (b - a).normalized() * speed;
    out.push_back(f);
  }
  return out;
}

}  // namespace

TEST_CASE("compass headings and wrapping bands", "[unit]") {
  using pav::recordings::compassHeadingDeg;
  REQUIRE(compassHeadingDeg({0, 1}) == Approx(0.0));
  REQUIRE(compassHeadingDeg({1, 0}) == Approx(90.0));
  REQUIRE(compassHeadingDeg({0, -1}) == Approx(180.0));
  REQUIRE(compassHeadingDeg({-1, 0}) == Approx(270.0));
  REQUIRE(pav::recordings::inHeadingBand(350.0, 315.0, 45.0));
  REQUIRE(pav::recordings::inHeadingBand(10.0, 315.0, 45.0));
  REQUIRE_FALSE(pav::recordings::inHeadingBand(90.0, 315.0, 45.0));
}

TEST_CASE("corridor: lateral and vertical excess, the layer of the direction flown", "[unit]") {
  const Scenario sc = corridor();
  const auto& w = sc.airspace.airways[0];
  const auto east = Eigen::Vector3d(5, 0, 0), west = Eigen::Vector3d(-5, 0, 0);
  // Eastbound at 25 m on the centreline: inside; at 35 m: 5 m above its layer.
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {100, 0, 25}, east).deviation_m == 0.0);
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {100, 0, 35}, east).deviation_m == Approx(5.0));
  // Westbound the other way round.
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {100, 0, 35}, west).deviation_m == 0.0);
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {100, 0, 25}, west).deviation_m == Approx(5.0));
  // 8 m north and 3 m above the eastbound layer: 3 m out laterally, 3 m vertically.
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {100, 8, 33}, east).deviation_m ==
          Approx(std::hypot(3.0, 3.0)));
  // Past the end of the polyline: the distance from its end point.
  REQUIRE(pav::recordings::corridorFix(w, sc.airspace.layers, {212, 0, 25}, east).deviation_m == Approx(7.0));
  auto oneway = w;
  oneway.two_way = false;
  REQUIRE(pav::recordings::corridorFix(oneway, sc.airspace.layers, {100, 0, 25}, west).wrong_way);
}

TEST_CASE("gates: crossing through, beside and backwards", "[unit]") {
  const pav::recordings::GateSpec g{Eigen::Vector3d(50, 0, 25), Eigen::Vector2d(6, 4), 90.0, 1};
  auto c = pav::recordings::gateCrossing(g, {49, 1, 26}, {51, 1, 26});
  REQUIRE(c.crossed);
  REQUIRE(c.inside);
  REQUIRE(c.lateral_m == Approx(-1.0));  // north of an eastbound gate is its left
  REQUIRE(c.vertical_m == Approx(1.0));
  c = pav::recordings::gateCrossing(g, {49, 4, 25}, {51, 4, 25});
  REQUIRE(c.crossed);
  REQUIRE_FALSE(c.inside);
  REQUIRE_FALSE(pav::recordings::gateCrossing(g, {51, 0, 25}, {49, 0, 25}).crossed);  // the wrong way
}

TEST_CASE("geofence depth: inside, outside, above, inactive", "[unit]") {
  pav::recordings::GeofenceSpec g;
  g.polygon_W = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  g.floor_m = 5.0;
  g.ceiling_m = 50.0;
  g.active_from_s = 10.0;
  g.active_until_s = 20.0;
  REQUIRE(pav::recordings::geofenceDepth(g, {3, 5, 20}, 15.0) == Approx(3.0));
  REQUIRE(pav::recordings::geofenceDepth(g, {5, 5, 6}, 15.0) == Approx(1.0));  // 1 m above its floor
  REQUIRE(pav::recordings::geofenceDepth(g, {12, 5, 20}, 15.0) == 0.0);
  REQUIRE(pav::recordings::geofenceDepth(g, {5, 5, 60}, 15.0) == 0.0);
  REQUIRE(pav::recordings::geofenceDepth(g, {5, 5, 20}, 5.0) == 0.0);
  REQUIRE(pav::recordings::geofenceDepth(g, {5, 5, 20}, 20.0) == 0.0);
}

TEST_CASE("metrics: a flight along the airway through both gates", "[unit]") {
  const Scenario sc = corridor();
  const auto frames = line({0, 0, 25}, {200, 0, 25});
  const auto m = pav::recordings::computeAirspaceMetrics(sc, frames, {});
  REQUIRE(m.has_airspace);
  REQUIRE(m.gates == 2);
  REQUIRE(m.gates_passed == 2);
  REQUIRE(m.gates_in_order == 2);
  REQUIRE(m.gates_missed == 0);
  REQUIRE(*m.airway_deviation_rms_m == 0.0);
  REQUIRE(m.time_outside_airway_s == 0.0);
  REQUIRE(m.geofence_violations == 0);
  // Ideal: start -> gate 1 -> gate 2 = 150 m; flown to gate 2 = 150 m (to the frame after the crossing).
  REQUIRE(*m.route_ideal_m == Approx(150.0));
  REQUIRE(*m.route_flown_m == Approx(150.0).margin(0.11));
  REQUIRE(*m.route_efficiency == Approx(1.0).margin(1e-3));
  REQUIRE(*m.route_ideal_time_s == Approx(15.0));
  REQUIRE(*m.route_time_s == Approx(15.0).margin(0.011));
}

TEST_CASE("metrics: a flight that leaves the corridor, cuts a geofence and skips a gate", "[unit]") {
  const Scenario sc = corridor();
  // East at 25 m to x = 90 ... then north-east through the fence's corner to (110, 30), then back down to
  // gate 2's line: gate 1 passed, the fence entered once, gate 2 missed (passed beside, 30 m north).
  auto frames = line({0, 0, 25}, {90, 0, 25});
  const auto leg = line({90, 0, 25}, {110, 30, 25});
  const auto leg2 = line({110, 30, 25}, {200, 30, 25});
  for (auto part : {leg, leg2}) {
    const double t0 = frames.back().t_s;
    for (std::size_t k = 1; k < part.size(); ++k) {
      part[k].t_s += t0;
      part[k].tick = static_cast<std::int64_t>(std::lround(part[k].t_s * 1000.0));
      frames.push_back(part[k]);
    }
  }
  const auto m = pav::recordings::computeAirspaceMetrics(sc, frames, {});
  REQUIRE(m.gates_passed == 1);
  REQUIRE(m.gates_missed == 1);
  REQUIRE(m.gates_in_order == 1);
  REQUIRE_FALSE(m.route_flown_m.has_value());  // not every gate passed
  REQUIRE(m.geofence_violations == 1);
  // Inside the fence from y = 10 on: to (110, 30) and along y = 30 from x = 110 to 120: 10 m / 10 m/s = 1 s,
  // plus the diagonal from y = 10 (x = 96.67) to (110, 30): 24.04 m / 10 m/s.
  const double diagonal = std::hypot(110.0 - (90.0 + 20.0 * 10.0 / 30.0), 20.0);
  REQUIRE(m.geofence_time_s == Approx(diagonal / 10.0 + 1.0).margin(0.03));
  // Deepest on the diagonal x = 90 + 2 y / 3 where the east and south edges are equally far: y = 24, 14 m.
  REQUIRE(m.geofence_max_depth_m == Approx(14.0).margin(0.05));
  // Outside the corridor once 5 m north of the centreline (y > 5 on the diagonal, x > 93.33).
  REQUIRE(m.time_outside_airway_s > 0.0);
  REQUIRE(*m.airway_deviation_max_m == Approx(25.0).margin(0.05));  // 30 m north, half-width 5
}

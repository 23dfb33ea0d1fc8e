// SAGAT probes in a flight: the truth of each query against independent oracles (the world's own clearance
// query, surface samples, the airspace monitor's recorded separation, a rotation by the attitude quaternion),
// over random cities; the flight frame for frame the same with probes as without, however long the answerer
// takes; the next gate as the HUD counts it.
#include "trainer/session/sagat_probes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/random.hpp"
#include "core/units.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/airspace_geometry.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace {

using pav::recordings::SagatQuery;
using pav::recordings::Scenario;
using pav::trainer::World;
namespace pt = pav::trainer;

// Boxes and L-shaped prism buildings at random places, sizes and turns.
Scenario randomCity(std::uint64_t seed) {
  pav::core::Rng rng(seed);
  Scenario sc;
  sc.seed = seed;
  for (int i = 0; i < 12; ++i) {
    pav::recordings::ObstacleSpec o;
    o.id = i + 1;
    o.size_m = Eigen::Vector3d(rng.uniform(1, 12), rng.uniform(1, 12), rng.uniform(2, 30));
    o.center_W = Eigen::Vector3d(rng.uniform(-60, 60), rng.uniform(-60, 60), 0.5 * o.size_m.z());
    o.n_points = 3;
    sc.obstacles.push_back(o);
  }
  for (int i = 0; i < 6; ++i) {
    pav::recordings::BuildingSpec b;
    b.id = 1000 + i;
    const Eigen::Vector2d c(rng.uniform(-60, 60), rng.uniform(-60, 60));
    const double a = rng.uniform(0, 2 * pav::core::kPi), w = rng.uniform(4, 15), l = w + rng.uniform(3, 15);
    const Eigen::Rotation2Dd r(a);
    // An L: the inner corner is where the nearest point is not a vertex's nor one wall's.
    for (const Eigen::Vector2d& v : {Eigen::Vector2d(0, 0), Eigen::Vector2d(l, 0), Eigen::Vector2d(l, w),
                                     Eigen::Vector2d(w, w), Eigen::Vector2d(w, l), Eigen::Vector2d(0, l)})
      b.footprint_W.push_back(c + r * v);
    // Its bounds as the scenario reader sets them (the world's grid finds it by them).
    Eigen::Vector2d lo = b.footprint_W.front(), hi = lo;
    for (const auto& q : b.footprint_W) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    b.center_W = 0.5 * (lo + hi);
    b.size_m = hi - lo;
    b.base_m = 0;
    b.top_m = rng.uniform(5, 40);
    sc.city.buildings.push_back(b);
  }
  return sc;
}

// The bearing clockwise from the nose, from the body-frame direction (x forward, y left).
double bodyBearing(const Eigen::Vector3d& d_W, double yaw) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d d_B = q.inverse() * d_W;
  double b = std::atan2(-d_B.y(), d_B.x()) * 180.0 / pav::core::kPi;
  return b < 0 ? b + 360.0 : b;
}

// Surface samples of every obstacle near p: boxes on a grid of their faces, prisms through the sensor's
// lattice (appendPrismPoints), spacing s.
std::vector<Eigen::Vector3d> surfaceSamples(const World& w, const Eigen::Vector3d& p, double range,
                                            double s) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& b : w.boxes) {
    const Eigen::Vector3d lo = b.center_W - 0.5 * b.size_m, hi = b.center_W + 0.5 * b.size_m;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = std::max(1, static_cast<int>(std::ceil((hi[u] - lo[u]) / s)));
      const int nv = std::max(1, static_cast<int>(std::ceil((hi[v] - lo[v]) / s)));
      for (const double side : {lo[axis], hi[axis]})
        for (int i = 0; i <= nu; ++i)
          for (int j = 0; j <= nv; ++j) {
            Eigen::Vector3d q;
            q[axis] = side;
            q[u] = lo[u] + (hi[u] - lo[u]) * i / nu;
            q[v] = lo[v] + (hi[v] - lo[v]) * j / nv;
            if ((q - p).norm() <= range) out.push_back(q);
          }
    }
  }
  for (const auto& pr : w.prisms) pav::trainer::appendPrismPoints(pr, s, false, p, range, out);
  return out;
}

}  // namespace

TEST_CASE(
    "the nearest obstacle: its distance the world's exact one, its bearing a surface sample's (random "
    "cities)",
    "[unit]") {
  int checked = 0, bearings = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Scenario sc = randomCity(seed);
    const World w = pt::buildWorld(sc);
    pav::core::Rng rng(seed + 100);
    for (int k = 0; k < 25; ++k) {
      const Eigen::Vector3d p(rng.uniform(-70, 70), rng.uniform(-70, 70), rng.uniform(0.5, 45));
      const double yaw = rng.uniform(-pav::core::kPi, pav::core::kPi);
      const auto truth = pt::sagatTruth(SagatQuery::kObstacle, w, sc, 0.0, p, yaw, 1);
      const auto exact = pt::distanceToObstacles(w, 0.0, p);
      REQUIRE(exact);
      REQUIRE(truth.distance_m);
      INFO("seed " << seed << " p " << p.transpose() << " yaw " << yaw);
      CHECK(*truth.distance_m == Approx(*exact).margin(1e-9));
      ++checked;
      if (*exact < 1.0 || !truth.bearing_deg) continue;
      // Some sample as near as the truth (within the lattice's reach) lies on the truth's bearing.
      const double s = 0.1;
      bool on_bearing = false;
      for (const auto& q : surfaceSamples(w, p, *exact + s, s)) {
        const Eigen::Vector3d d = q - p;
        if (d.norm() > *exact + s || d.head<2>().norm() < 1e-6) continue;
        const double off =
            std::abs(pav::recordings::bearingDifference_deg(bodyBearing(d, yaw), *truth.bearing_deg));
        on_bearing = on_bearing || off <= std::atan2(2 * s, d.head<2>().norm()) * 180 / pav::core::kPi + 1e-6;
      }
      CHECK(on_bearing);
      ++bearings;
    }
  }
  CHECK(checked == 150);
  CHECK(bearings > 60);
}

TEST_CASE("bearings clockwise from the nose, from above, steep ones not scored, past range none", "[unit]") {
  Scenario sc;
  pav::recordings::ObstacleSpec o;
  o.center_W = {10, 0, 1};
  o.size_m = {2, 2, 2};
  sc.obstacles = {o};
  const World w = pt::buildWorld(sc);
  const auto at = [&](const Eigen::Vector3d& p, double yaw_deg) {
    return pt::sagatTruth(SagatQuery::kObstacle, w, sc, 0, p, yaw_deg * pav::core::kPi / 180, 1);
  };
  CHECK(*at({0, 0, 1}, 0).bearing_deg == Approx(0).margin(1e-9));  // ahead
  CHECK(*at({0, 0, 1}, 0).distance_m == Approx(9));
  CHECK(*at({10, 10, 1}, 0).bearing_deg == Approx(90));  // the box south of a nose pointing east: right
  CHECK(*at({10, -10, 1}, 0).bearing_deg == Approx(270));
  CHECK(*at({10, -10, 1}, 90).bearing_deg == Approx(0).margin(1e-9));  // nose north, box north
  CHECK_FALSE(at({10, 0, 20}, 0).bearing_deg.has_value());             // straight below
  CHECK(*at({10, 0, 20}, 0).distance_m == Approx(18));
  CHECK_FALSE(at({2000, 0, 1}, 0).distance_m.has_value());  // nothing within 1000 m
  CHECK(*pt::sagatTruth(SagatQuery::kAltitude, w, sc, 0, {3, 4, 7.5}, 0, 1).distance_m == 7.5);
}

TEST_CASE("nose north (yaw +90 deg): a box to the east is to the right", "[unit]") {
  Scenario sc;
  pav::recordings::ObstacleSpec o;
  o.center_W = {10, 0, 1};
  sc.obstacles = {o};
  const World w = pt::buildWorld(sc);
  const auto t = pt::sagatTruth(SagatQuery::kObstacle, w, sc, 0, {0, 0, 1}, pav::core::kPi / 2, 1);
  CHECK(*t.bearing_deg == Approx(90));
}

namespace {

// A person who takes their time: the wall clock runs on while the simulation waits.
class SlowAnswerer final : public pt::SagatAnswerer {
 public:
  std::optional<std::vector<pav::recordings::SagatAnswer>> answer(const pt::SagatAsk& ask) override {
    asked.push_back(ask);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    return std::vector<pav::recordings::SagatAnswer>(ask.queries.size());
  }
  std::string source() const override { return "window"; }
  std::vector<pt::SagatAsk> asked;
};

pav::recordings::Session fly(const Scenario& sc, pt::SessionComponent* extra) {
  const World w = pt::buildWorld(sc);
  auto sensor = pt::makeSensor(sc, w);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  std::vector<pt::SessionComponent*> comps;
  if (extra) comps.push_back(extra);
  return pt::runSession(sc, w, pilot, *sensor, comps);
}

}  // namespace

TEST_CASE("a probe freezes the flight: the same frames with probes as without, the truth the frame's",
          "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/study-dense-traffic.json");
  sc.duration_s = 12.0;
  const auto plain = fly(sc, nullptr);
  const World w = pt::buildWorld(sc);
  SlowAnswerer slow;
  const std::vector<double> times = {0.0, 2.5, 2.5, 7.0004, 11.5};
  const auto queries = pt::sagatQueriesFor({}, sc, w);
  REQUIRE(queries.size() == 4);  // the scenario has traffic and gates
  pt::SagatProbes probes(times, queries, sc, w, slow);
  const auto with = fly(sc, &probes);
  REQUIRE(with.frames.size() == plain.frames.size());
  for (std::size_t i = 0; i < plain.frames.size(); ++i)
    REQUIRE(pav::recordings::frameDifference(plain.frames[i], with.frames[i]).empty());
  const auto& g = probes.result();
  REQUIRE(g.probes.size() == times.size());
  REQUIRE(slow.asked.size() == times.size());
  std::size_t events = 0;
  for (const auto& e : with.events) events += e.type == "sagat_probe" ? 1 : 0;
  CHECK(events == times.size());
  const double dt = 1.0 / sc.control_hz;
  for (std::size_t k = 0; k < g.probes.size(); ++k) {
    const auto& p = g.probes[k];
    INFO("probe " << k << " at " << p.t_s);
    // At the first control tick at or after its time, whose frame holds the state the truth was taken from.
    CHECK(p.t_s >= times[k] - 1e-9);
    CHECK(p.t_s < times[k] + dt + 1e-9);
    const auto f =
        std::find_if(with.frames.begin(), with.frames.end(), [&](const auto& x) { return x.tick == p.tick; });
    REQUIRE(f != with.frames.end());
    CHECK(f->t_s == p.t_s);
    for (const auto& it : p.items) {
      if (it.query == SagatQuery::kAltitude) CHECK(*it.truth.distance_m == Approx(f->p_WB.z()).margin(1e-12));
      if (it.query == SagatQuery::kTraffic) {
        // The airspace monitor's nearest traffic, centre to centre, through its own index.
        const auto sep = std::find_if(f->extra.begin(), f->extra.end(),
                                      [](const auto& x) { return x.name == "traffic.separation"; });
        REQUIRE(sep != f->extra.end());
        if (sep->value && *sep->value <= 1000)
          CHECK(*it.truth.distance_m == Approx(*sep->value).margin(1e-9));
        else
          CHECK_FALSE(it.truth.distance_m.has_value());
      }
      CHECK(it.answer.kind == pav::recordings::SagatAnswer::Kind::kUnknown);  // the answerer's
    }
  }
}

TEST_CASE("the obstacle truth of a flight is its recorded clearance plus the hull (no traffic)",
          "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/u-trap.json");
  const World w = pt::buildWorld(sc);
  SlowAnswerer slow;
  std::vector<double> times;
  for (double t = 0.5; t < sc.duration_s; t += 0.75) times.push_back(t);
  pt::SagatProbes probes(times, {SagatQuery::kObstacle}, sc, w, slow);
  const auto s = fly(sc, &probes);
  int compared = 0;
  for (const auto& p : probes.result().probes) {
    const auto f =
        std::find_if(s.frames.begin(), s.frames.end(), [&](const auto& x) { return x.tick == p.tick; });
    REQUIRE(f != s.frames.end());
    REQUIRE(f->clearance_m);
    if (*f->clearance_m <= 0) continue;
    CHECK(*p.items[0].truth.distance_m - sc.vehicle.arm_radius_m == Approx(*f->clearance_m).margin(1e-9));
    ++compared;
  }
  CHECK(compared > 5);
}

TEST_CASE("the next gate: the first the HUD has not counted, none once all are flown", "[unit]") {
  const auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/lesson-first-gates.json");
  const World w = pt::buildWorld(sc);
  const auto gates = pav::recordings::gatesInOrder(sc.airspace);
  REQUIRE(gates.size() >= 2);
  const Eigen::Vector3d p(1, 2, 3);
  for (std::size_t k = 0; k < gates.size(); ++k) {
    const auto t = pt::sagatTruth(SagatQuery::kGate, w, sc, 0, p, 0, gates[k].order);
    CHECK(*t.distance_m == Approx((gates[k].center_W - p).norm()));
    CHECK_FALSE(t.bearing_deg.has_value());
  }
  CHECK_FALSE(pt::sagatTruth(SagatQuery::kGate, w, sc, 0, p, 0, gates.back().order + 1).distance_m);
  // The component counts the gates from the events, as the HUD does, and asks no gate once all are flown.
  SlowAnswerer slow;
  pt::SagatProbes probes({0.0, 1.0}, {SagatQuery::kGate, SagatQuery::kAltitude}, sc, w, slow);
  pav::vehicle::VehicleState st;
  st.p_WB = p;
  pt::TickContext ctx{0, 0.0, sc, w, st};
  probes.onEvent({0, 0.0, "gate", "gate " + std::to_string(gates[0].order) + " passed in order"});
  probes.beforeControl(ctx);
  REQUIRE(probes.result().probes.size() == 1);
  CHECK(*probes.result().probes[0].items[0].truth.distance_m == Approx((gates[1].center_W - p).norm()));
  probes.onEvent({0, 0.0, "gate", "gate " + std::to_string(gates.back().order) + " passed out of order"});
  pt::TickContext later{1000, 1.0, sc, w, st};
  probes.beforeControl(later);
  REQUIRE(probes.result().probes.size() == 2);
  REQUIRE(probes.result().probes[1].items.size() == 1);
  CHECK(probes.result().probes[1].items[0].query == SagatQuery::kAltitude);
}

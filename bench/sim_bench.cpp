// Simulated seconds per wall second for the head-on scenario, against the
// bare vehicle (ODE and controller only) in the same run; and control ticks
// per second with the points sensor down a street of 100 buildings and
// through a city of 10 000, the city against the street.
#include <benchmark/benchmark.h>

#include <map>

#include "input/cruise_pilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sagat_probes.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"
#include "vehicle/vehicle.hpp"

namespace {

const pav::recordings::Scenario& headon() {
  static const auto s = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  return s;
}

void headonPoints(benchmark::State& state) {
  const bool serialise = state.range(0) != 0;
  for (auto _ : state) {
    auto session = pav::trainer::runSession(headon());
    if (serialise) benchmark::DoNotOptimize(pav::recordings::sessionJson(session));
    benchmark::DoNotOptimize(session.summary);
  }
  state.counters["rate"] = benchmark::Counter(headon().duration_s * static_cast<double>(state.iterations()),
                                              benchmark::Counter::kIsRate);
}

void physicsOnly(benchmark::State& state) {
  const auto& sc = headon();
  const double dt = 1.0 / sc.physics_hz;
  const auto n = static_cast<long>(sc.duration_s * sc.physics_hz);
  std::vector<pav::vehicle::Box> boxes;
  for (const auto& o : sc.obstacles) boxes.push_back({o.id, o.center_W, o.size_m});
  pav::vehicle::VehicleState initial;
  initial.p_WB = sc.initial_position_W;
  initial.rotor_thrust_n.fill(sc.vehicle.mass_kg * sc.vehicle.gravity_mps2 / 4);
  const pav::vehicle::Command hover{0, 0, 0, sc.vehicle.mass_kg * sc.vehicle.gravity_mps2};
  for (auto _ : state) {
    pav::vehicle::Simulation sim(sc.vehicle, boxes, initial, dt);
    for (long i = 0; i < n; ++i) sim.step(hover);
    benchmark::DoNotOptimize(sim.state());
  }
  state.counters["rate"] = benchmark::Counter(sc.duration_s * static_cast<double>(state.iterations()),
                                              benchmark::Counter::kIsRate);
}

// Rows of buildings 25 m apart both ways (12 m square, 10 to 38 m tall, 8 points on the surface each), the
// vehicle cruising at 2 m/s, 5 m up, down the street between the middle two rows. The street: 2 rows of 50;
// the city: 100 rows of 100, the same street in its middle.
struct City {
  pav::recordings::Scenario sc;
  pav::trainer::World world;
  explicit City(int rows, int per_row) {
    sc = headon();
    sc.name = "city";
    sc.duration_s = 30.0;
    sc.obstacles.clear();
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < per_row; ++c) {
        pav::recordings::ObstacleSpec b;
        b.id = static_cast<int>(sc.obstacles.size()) + 1;
        b.size_m = Eigen::Vector3d(12.0, 12.0, 10.0 + (7 * r + 3 * c) % 29);
        b.center_W = Eigen::Vector3d(25.0 * c, 25.0 * (r - rows / 2) + 12.5, 0.5 * b.size_m.z());
        b.n_points = 8;
        b.sampling = pav::recordings::ObstacleSpec::Sampling::kSurface;
        sc.obstacles.push_back(b);
      }
    }
    sc.initial_position_W = Eigen::Vector3d(12.5 * per_row, 0.0, 5.0);  // halfway down the street
    sc.initial_velocity_W = Eigen::Vector3d(2.0, 0.0, 0.0);
    sc.pilot.altitude_m = 5.0;
    world = pav::trainer::buildWorld(sc);
  }
};

const City& city(int rows, int per_row) {
  static std::map<int, City> cities;
  auto it = cities.find(rows * 100000 + per_row);
  if (it == cities.end()) it = cities.try_emplace(rows * 100000 + per_row, rows, per_row).first;
  return it->second;
}

// The loop over a prebuilt world (built once, as `fly` does) with the points sensor; arg: its range
// (sensor.far_m), in metres.
void cityPoints(benchmark::State& state, int rows, int per_row) {
  const City& c = city(rows, per_row);
  pav::recordings::Scenario sc = c.sc;
  sc.sensor.far_m = static_cast<double>(state.range(0));
  std::size_t ticks = 0, points = 0;
  for (auto _ : state) {
    pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
    pav::trainer::PointsSensor sensor(c.world, sc.sensor.far_m);
    auto session = pav::trainer::runSession(sc, c.world, pilot, sensor);
    ticks += session.frames.size();
    points = session.frames.back().n_points;
    benchmark::DoNotOptimize(session.summary);
  }
  state.counters["rate"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
  state.counters["buildings"] = static_cast<double>(sc.obstacles.size());
  state.counters["points_in_range"] = static_cast<double>(points);
}

void streetPoints(benchmark::State& state) {
  cityPoints(state, 2, 50);
}
void cityOfTenThousand(benchmark::State& state) {
  cityPoints(state, 100, 100);
}

// One SAGAT probe's truth (the four queries, the nearest obstacle by brute force over every object) against
// the per-tick clearance (the world's grid), from points along the street of the city of rows x 100.
template <class Query>
void alongStreet(benchmark::State& state, Query query) {
  const City& c = city(static_cast<int>(state.range(0)), 100);
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d p =
        c.sc.initial_position_W + Eigen::Vector3d(0.37 * static_cast<double>(k++ % 100), 0, 0);
    query(c, p);
  }
  state.counters["rate"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void sagatTruth(benchmark::State& state) {
  alongStreet(state, [](const City& c, const Eigen::Vector3d& p) {
    for (std::size_t q = 0; q < pav::recordings::kSagatQueries; ++q)
      benchmark::DoNotOptimize(pav::trainer::sagatTruth(static_cast<pav::recordings::SagatQuery>(q), c.world,
                                                        c.sc, 0.0, p, 0.3, 1));
  });
}

void clearanceQuery(benchmark::State& state) {
  alongStreet(state, [](const City& c, const Eigen::Vector3d& p) {
    benchmark::DoNotOptimize(pav::trainer::distanceToObstacles(c.world, 0.0, p));
  });
}

}  // namespace

// A probe (rows of 100 buildings: 2, the street; 100, the city of 10 000) and the clearance query of a tick.
BENCHMARK(sagatTruth)->Name("sagat/probe_truth")->Arg(2)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(clearanceQuery)->Name("sagat/clearance")->Arg(2)->Arg(100)->Unit(benchmark::kMicrosecond);

// Arg 0: the loop alone; 1: and the session serialised to JSON text, as `fly --record` does.
BENCHMARK(headonPoints)->Name("sim/headon_points")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(physicsOnly)->Name("sim/physics_only")->Unit(benchmark::kMillisecond);
// Control ticks per second; the ratio table compares the city with the street.
// 200 m: the default far plane (the city has 6x the street's points in range); 50 m: about as many in both.
BENCHMARK(streetPoints)->Name("sim/street_points")->Arg(200)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK(cityOfTenThousand)->Name("sim/city_points")->Arg(200)->Arg(50)->Unit(benchmark::kMillisecond);

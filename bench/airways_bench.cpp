// downtown-airways with traffic, simulated seconds per wall second with the points sensor and the
// stereo camera; and how a control tick's cost grows with the city (100, 1 000, 10 000 buildings), with
// traffic on downtown's airways (0, 10, 100, 1 000 PAVs: more of them in range) and with traffic over an area
// that grows with it (10, 100, 1 000 PAVs at one density), each against the smallest in the same run.
// The dense-traffic study scenario's real-time factor with the points sensor, and 10 000 sampled
// moving obstacles against one.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "core/random.hpp"
#include "input/cruise_pilot.hpp"
#include "input/sdl_events.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace {

const pav::recordings::Scenario& downtown() {
  static const auto s =
      pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/downtown-airways.json");
  return s;
}

pav::recordings::Session fly(const pav::recordings::Scenario& sc, const pav::trainer::World& world) {
  static pav::input::SdlEventPump pump;
  pav::trainer::PilotChoice choice;
  choice.kind = pav::trainer::PilotChoice::Kind::kScript;
  choice.file = PAV_SOURCE_DIR "/assets/pilots/airway-autopilot.json";
  auto pilot = pav::trainer::makePilot(choice, sc, {}, pump);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  return pav::trainer::runSession(sc, world, *pilot, *sensor);
}

// The whole built-in (130 s simulated, 7 PAVs) with its points sensor; arg 1: the stereo camera at 20 Hz
// over the first 10 s.
void downtownAirways(benchmark::State& state) {
  auto sc = downtown();
  if (state.range(0) == 1) {
    sc.sensor.type = pav::recordings::SensorSpec::Type::kStereo;
    sc.sensor.rate_hz = 20.0;
    sc.duration_s = 10.0;
  }
  const auto world = pav::trainer::buildWorld(sc);
  for (auto _ : state) benchmark::DoNotOptimize(fly(sc, world).summary);
  state.counters["rate"] = benchmark::Counter(sc.duration_s * static_cast<double>(state.iterations()),
                                              benchmark::Counter::kIsRate);
}

// A square grid of n buildings (downtown's blocks and heights), the vehicle on the route down its middle
// street; 20 s simulated, control ticks per second.
pav::recordings::Scenario cityOf(int n) {
  auto sc = downtown();
  const int side = static_cast<int>(std::lround(std::sqrt(n)));
  auto& g = sc.city.grid;
  g.blocks_x = g.blocks_y = side;
  g.vacancy = 0.0;
  const double pitch = g.block_m.x() + g.street_m;
  // The street y = 0 in the middle (between rows side/2 - 1 and side/2), x from the west edge.
  g.origin_W = Eigen::Vector2d(-0.5 * side * pitch, -0.5 * side * pitch + 0.5 * g.street_m);
  sc.airspace = {};
  sc.traffic = {};
  sc.wind = {};
  sc.initial_position_W = Eigen::Vector3d(g.origin_W.x() - 10.0, 0.0, 29.0);
  sc.airspace.route_W = {sc.initial_position_W, sc.initial_position_W + Eigen::Vector3d(500.0, 0.0, 0.0)};
  sc.duration_s = 20.0;
  return sc;
}

void buildings(benchmark::State& state) {
  const auto sc = cityOf(static_cast<int>(state.range(0)));
  const auto world = pav::trainer::buildWorld(sc);
  std::size_t ticks = 0;
  for (auto _ : state) ticks += fly(sc, world).frames.size();
  state.counters["rate"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
  state.counters["buildings"] = static_cast<double>(world.n_buildings);
}

// downtown-airways with n PAVs in its two flows (half each way), spawning 2 s apart, over its first 30 s.
void traffic(benchmark::State& state) {
  auto sc = downtown();
  const int n = static_cast<int>(state.range(0));
  sc.duration_s = 30.0;
  sc.traffic.flows[0].count = n / 2;
  sc.traffic.flows[1].count = n - n / 2;
  for (auto& f : sc.traffic.flows) {
    f.interval_s = 2.0;
    f.jitter_s = 0.5;
    f.first_t_s = -60.0;  // already spread along the airways when the session starts
  }
  if (n == 0) sc.traffic = {};
  const auto world = pav::trainer::buildWorld(sc);
  std::size_t ticks = 0;
  for (auto _ : state) ticks += fly(sc, world).frames.size();
  state.counters["rate"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
  state.counters["pavs"] = static_cast<double>(world.traffic.count);
}

// n PAVs over an area that grows with n (the same density: about 10 per 300 m square), each flying east or
// west at 8 m/s at 40 m, all in the air from the start; the vehicle on the route across the middle at 29 m
// for 20 s. The traffic the sensor and the checks see stays about the same, so the tick should too.
void trafficArea(benchmark::State& state) {
  auto sc = cityOf(100);
  sc.city = {};
  const int n = static_cast<int>(state.range(0));
  const double side = 300.0 * std::sqrt(n / 10.0);
  pav::core::Rng rng(7);
  for (int i = 0; i < n; ++i) {
    pav::recordings::TrafficPavSpec p;
    p.id = 50000 + i;
    const double x = rng.uniform(-0.5 * side, 0.5 * side), y = rng.uniform(-0.5 * side, 0.5 * side);
    const double dir = rng.uniform() < 0.5 ? -1.0 : 1.0;
    p.route = {{Eigen::Vector3d(x, y, 40.0), 8.0}, {Eigen::Vector3d(x + dir * 400.0, y, 40.0), 8.0}};
    sc.traffic.pavs.push_back(p);
  }
  sc.initial_position_W = Eigen::Vector3d(-60.0, 0.0, 29.0);
  sc.airspace.route_W = {sc.initial_position_W, sc.initial_position_W + Eigen::Vector3d(500.0, 0.0, 0.0)};
  pav::recordings::validate(sc);
  const auto world = pav::trainer::buildWorld(sc);
  std::size_t ticks = 0;
  for (auto _ : state) ticks += fly(sc, world).frames.size();
  state.counters["rate"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
  state.counters["pavs"] = static_cast<double>(world.traffic.count);
}

// Sessions of sc flown by its cruise pilot with the points sensor: simulated seconds per wall second.
void cruiseWithPoints(benchmark::State& state, const pav::recordings::Scenario& sc,
                      const pav::trainer::World& world) {
  for (auto _ : state) {
    pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
    pav::trainer::PointsSensor sensor(world, sc.sensor.far_m);
    benchmark::DoNotOptimize(pav::trainer::runSession(sc, world, pilot, sensor).summary);
  }
  state.counters["rate"] = benchmark::Counter(sc.duration_s * static_cast<double>(state.iterations()),
                                              benchmark::Counter::kIsRate);
}

// The study scenario with conflicts (study-dense-traffic: oncoming and crossing PAVs in the vehicle's band)
// flown by its cruise pilot with the points sensor and the paper's field, its whole 80 s: sim s per wall s.
void denseTraffic(benchmark::State& state) {
  static const auto sc =
      pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/study-dense-traffic.json");
  const auto world = pav::trainer::buildWorld(sc);
  cruiseWithPoints(state, sc, world);
  state.counters["pavs"] = static_cast<double>(world.traffic.count);
}

// The head-on case with n sampled obstacles of its scenario (obstacles[], 2 m boxes of 50 surface points)
// drifting at 0.1 m/s on a 25 m grid of 100 columns, the paper's cube among them where it stands; 10 s with
// the points sensor: sim s per wall s.
void sampledObstacles(benchmark::State& state) {
  static const auto headon =
      pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  auto sc = headon;
  sc.duration_s = 10.0;
  const int n = static_cast<int>(state.range(0));
  pav::recordings::ObstacleSpec cube = sc.obstacles.front();
  sc.obstacles.clear();
  for (int i = 0; i < n; ++i) {
    pav::recordings::ObstacleSpec o = cube;
    o.id = i + 1;
    o.n_points = 50;
    o.sampling = pav::recordings::ObstacleSpec::Sampling::kSurface;
    o.velocity_W = Eigen::Vector3d(0.0, 0.1, 0.0);
    const int r = i / 100 - n / 200, c = i % 100;
    if (i != n / 2) o.center_W = cube.center_W + Eigen::Vector3d(25.0 * c, 25.0 * r + 12.5, 0.0);
    sc.obstacles.push_back(o);
  }
  const auto world = pav::trainer::buildWorld(sc);
  cruiseWithPoints(state, sc, world);
}

}  // namespace

BENCHMARK(denseTraffic)->Name("airways/dense_traffic")->Unit(benchmark::kMillisecond);
BENCHMARK(sampledObstacles)->Name("sim/sampled_obstacles")->Arg(1)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(downtownAirways)->Name("airways/downtown")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(buildings)
    ->Name("airways/buildings")
    ->Arg(100)
    ->Arg(1024)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(traffic)
    ->Name("airways/traffic")
    ->Arg(0)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(trafficArea)
    ->Name("airways/traffic_area")
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

// The safety suite's speed: encounters per second on one core (the paper's assist and the improved one), and
// what one control tick of the improved assist costs against the paper's field on the same cloud.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "avoidance/improved.hpp"
#include "recordings/pilot_script.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace {

using namespace pav;

// Two encounters of each family: the suite's mix.
const std::vector<safety::Encounter>& sample() {
  static const auto list = safety::makeEncounters(
      1, 0, 2 * safety::kFamilyCount,
      recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless);
  return list;
}

void encounters(benchmark::State& state) {
  const auto cond = safety::conditions(state.range(0) ? "improved" : "paper", false)[1];
  std::size_t flown = 0;
  for (auto _ : state) {
    for (const auto& e : sample()) {
      benchmark::DoNotOptimize(safety::fly(e, safety::scenarioFor(e, cond, {})).summary);
      ++flown;
    }
  }
  state.counters["rate"] = benchmark::Counter(static_cast<double>(flown), benchmark::Counter::kIsRate);
}

// The paper's head-on cloud seen from 4 m short of the cube at 2 m/s, the vehicle moving 1 cm a tick: what
// the field works on at each control tick of the head-on approach.
struct Approach {
  recordings::Scenario sc;
  trainer::World world;
  Approach()
      : sc(recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json")),
        world(trainer::buildWorld(sc)) {}
  vehicle::VehicleState at(long tick) const {
    vehicle::VehicleState s;
    s.p_WB = Eigen::Vector3d(7.0 + 0.01 * static_cast<double>(tick % 100), 0.0, 1.0);
    s.v_WB_W = Eigen::Vector3d(2.0, 0.0, 0.0);
    return s;
  }
};

void tickPaper(benchmark::State& state) {
  const Approach a;
  trainer::PointsSensor sensor(a.world);
  long tick = 0;
  for (auto _ : state) {
    const auto s = a.at(tick);
    const auto r = sensor.read(tick, 0.005 * static_cast<double>(tick), s);
    benchmark::DoNotOptimize(trainer::fieldFromReading(a.sc.field, r, s.v_WB_W).force_total_B);
    ++tick;
  }
  state.SetItemsProcessed(state.iterations());
}

void tickImproved(benchmark::State& state) {
  const Approach a;
  trainer::PointsSensor sensor(a.world);
  avoidance::ImprovedAssist assist(a.sc.field, a.sc.converter, {}, a.sc.vehicle.arm_radius_m,
                                   a.sc.vehicle.mass_kg * a.sc.vehicle.gravity_mps2);
  long tick = 0;
  for (auto _ : state) {
    const auto s = a.at(tick);
    const double t = 0.005 * static_cast<double>(tick);
    const auto r = sensor.read(tick, t, s);
    benchmark::DoNotOptimize(
        assist.update(r.points_B, r.velocities_B, r.valid, s.p_WB, s.q_WB, s.v_WB_W, t).force_total_B);
    ++tick;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(encounters)->Name("safety/encounters")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(tickPaper)->Name("assist/tick_paper");
BENCHMARK(tickImproved)->Name("assist/tick_improved");

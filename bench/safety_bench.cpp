// The safety suite's speed: encounters per second on one core (the paper's assist and the improved one), and
// what one control tick of the improved assist costs against the paper's field on the same cloud.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "avoidance/filter.hpp"
#include "avoidance/improved.hpp"
#include "recordings/json/pilot_script.hpp"
#include "recordings/json/scenario_file.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/assist.hpp"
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
  const char* mode = state.range(0) == 0 ? "paper" : state.range(0) == 1 ? "improved" : "filter";
  const auto cond = safety::conditions(mode, false)[1];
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

// The same in a courtyard (the suite's u-trap encounter 10 of seed 1: three walls, thousands of points, most
// of them along the walls' length): the vehicle 1.5 m short of its back wall at 1 m/s, 1 cm a tick. Walls
// along the flight are what the memory's map stores most cells of.
struct Courtyard {
  safety::Encounter e;
  recordings::Scenario sc;
  trainer::World world;
  Eigen::Vector3d p0, dir;
  Courtyard()
      : e(sample()[10]),
        sc(safety::scenarioFor(e, safety::conditions("improved", false)[1], {})),
        world(trainer::buildWorld(sc)) {
    // The back wall is the obstacle the straight path meets last: fly toward the target from the start.
    const Eigen::Vector3d start = sc.initial_position_W;
    dir = (e.pilot.target_W - start).normalized();
    double best = 0.0;
    for (double s = 0.0; s < (e.pilot.target_W - start).norm(); s += 0.05) {
      const auto d = trainer::distanceToObstacles(world, 0.0, start + s * dir);
      if (d && *d < 1.5) break;
      best = s;
    }
    p0 = start + best * dir;
  }
  vehicle::VehicleState at(long tick) const {
    vehicle::VehicleState s;
    s.p_WB = p0 - 0.01 * static_cast<double>(tick % 100) * dir;
    s.v_WB_W = 1.0 * dir;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(dir.y(), dir.x()), Eigen::Vector3d::UnitZ()));
    return s;
  }
};

template <class Where>
void tickPaper(benchmark::State& state) {
  const Where a;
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

template <class Where>
void tickImproved(benchmark::State& state) {
  const Where a;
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

// The safety filter's tick: the sensor's read, the constraints, and the pilot's command (a full push ahead,
// as the careless pilot flies) through the QP.
template <class Where>
void tickFilter(benchmark::State& state) {
  const Where a;
  trainer::PointsSensor sensor(a.world);
  const auto& v = a.sc.vehicle;
  avoidance::SafetyFilter filter(
      a.sc.filter, {v.arm_radius_m, v.mass_kg, v.gravity_mps2, v.limits.max_tilt_rad, v.limits.max_thrust_n},
      a.sc.field, a.sc.converter, false);
  const double hover = v.mass_kg * v.gravity_mps2;
  long tick = 0;
  std::size_t changed = 0;
  for (auto _ : state) {
    const auto s = a.at(tick);
    const auto r = sensor.read(tick, 0.005 * static_cast<double>(tick), s);
    filter.update(r.points_B, r.velocities_B, r.valid, s.p_WB, s.q_WB, s.v_WB_W);
    benchmark::DoNotOptimize(filter.filter(0.0, 0.5, hover / std::cos(0.5)).pitch);
    changed += filter.last().changed;
    ++tick;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["changed"] = static_cast<double>(changed) / static_cast<double>(std::max<long>(tick, 1));
}

}  // namespace

BENCHMARK(encounters)->Name("safety/encounters")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(tickFilter<Approach>)->Name("assist/tick_filter");
BENCHMARK(tickFilter<Courtyard>)->Name("assist/courtyard_filter");
BENCHMARK(tickPaper<Approach>)->Name("assist/tick_paper");
BENCHMARK(tickImproved<Approach>)->Name("assist/tick_improved");
BENCHMARK(tickPaper<Courtyard>)->Name("assist/courtyard_paper");
BENCHMARK(tickImproved<Courtyard>)->Name("assist/courtyard_improved");

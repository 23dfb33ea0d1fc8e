// Simulated seconds per wall second for the head-on scenario, against the
// bare vehicle (ODE and controller only) in the same run.
#include <benchmark/benchmark.h>

#include "recordings/scenario.hpp"
#include "recordings/session.hpp"
#include "trainer/session/runner.hpp"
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

}  // namespace

// Arg 0: the loop alone; 1: and the session serialised to JSON text, as `fly --record` does.
BENCHMARK(headonPoints)->Name("sim/headon_points")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(physicsOnly)->Name("sim/physics_only")->Unit(benchmark::kMillisecond);

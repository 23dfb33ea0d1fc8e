// Flies a pilot on the bare vehicle (no world, no field): physics 1 kHz, control 200 Hz, as the trainer.
#pragma once

#include <functional>
#include <vector>

#include "input/pilot.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::test {

struct Flown {
  std::vector<double> t;
  std::vector<vehicle::VehicleState> state;
  std::vector<input::PilotSample> sample;
};

inline Flown fly(input::Pilot& pilot, double seconds, const vehicle::VehicleModel& model = {},
                 Eigen::Vector3d p0 = Eigen::Vector3d(0, 0, 1.5),
                 Eigen::Vector3d v0 = Eigen::Vector3d::Zero()) {
  vehicle::VehicleState s0;
  s0.p_WB = p0;
  s0.v_WB_W = v0;
  s0.rotor_thrust_n.fill(model.mass_kg * model.gravity_mps2 / 4.0);
  vehicle::Simulation sim(model, {}, s0, 0.001);
  Flown out;
  vehicle::Command cmd;
  const auto n = static_cast<std::int64_t>(seconds * 1000.0 + 0.5);
  for (std::int64_t tick = 0; tick <= n; ++tick) {
    if (tick % 5 == 0) {
      const double t = static_cast<double>(tick) * 0.001;
      auto s = pilot.sample(tick, t, sim.state());
      cmd = s.command;
      out.t.push_back(t);
      out.state.push_back(sim.state());
      out.sample.push_back(s);
    }
    sim.step(cmd);
  }
  return out;
}

}  // namespace pav::test

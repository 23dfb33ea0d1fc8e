// A human-operator model for simulated participants, after McRuer's
// crossover model (McRuer & Jex 1967): the operator adapts so that operator ×
// vehicle ≈ ω_c e^{-τ_e s} / s near crossover. The task pilot it wraps (an
// autopilot, a timeline) supplies the equalisation a trained operator adopts;
// this layer adds what the human cannot remove:
//
//   stick(s) = [K e^{-τ s} ideal(s) + Y cue(s)] / (T_N s + 1) + remnant(s)
//
// and Y the hand's yield to a haptic cue on the stick (Pilot::feel),
// with the effective reaction delay τ, the neuromuscular lag T_N, the gain K,
// and a remnant: seeded Gaussian noise through a first-order filter, in stick
// units. The model acts on the deviations of the task's command from trim
// (level, no yaw rate, hover thrust), normalised by the vehicle limits.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "core/random.hpp"
#include "input/pilot.hpp"

namespace pav::input {

/// One simulated participant.
struct OperatorParams {
  std::string id = "p0";
  double reaction_delay_s = 0.25;    // τ_e: McRuer & Jex report 0.2-0.4 s for compensatory tracking
  double neuromuscular_lag_s = 0.1;  // T_N: arm-stick lag, ~0.1 s
  double gain = 1.0;                 // K: 1 = the task pilot's own gain
  double remnant_std = 0.02;         // stationary standard deviation of the remnant, stick units ([-1, 1])
  double remnant_lag_s = 0.3;        // its first-order filter (band limit ~0.5 Hz)
  std::uint64_t seed = 1;            // the remnant's stream (scripts: 0 = derived from the session seed)
  // The hand's compliance to a haptic cue: stick deflection per unit of cue force (both full scale). The
  // hand yields to the force passively, through the neuromuscular lag but not the reaction delay (a
  // biomechanical response, not a decision). 0.5: a relaxed grip gives way by half the cue (Abbink's
  // "relax" task admittance is of this order); 0: a rigid grip, the cue is not felt.
  double haptic_yield = 0.5;
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const OperatorParams& params);

class HumanOperatorPilot : public Pilot {
 public:
  HumanOperatorPilot(std::unique_ptr<Pilot> task, const OperatorParams& params,
                     const vehicle::VehicleModel& model);
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override;
  void feel(const std::array<double, 4>& stick_force) override { felt_ = stick_force; }

 private:
  struct Past {
    double t_s;
    std::array<double, 4> u;
  };
  std::unique_ptr<Pilot> task_;
  OperatorParams params_;
  vehicle::VehicleModel model_;
  core::Rng noise_;
  std::deque<Past> history_;  // the task's stick deviations, oldest first, back to t - τ
  std::array<double, 4> lagged_{}, held_{}, remnant_{}, felt_{};
  double last_t_s_ = 0.0;
  bool started_ = false;
};

}  // namespace pav::input

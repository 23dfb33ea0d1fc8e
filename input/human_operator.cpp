#include "input/human_operator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "input/cruise_pilot.hpp"

namespace pav::input {
namespace {}  // namespace

void validate(const OperatorParams& p) {
  const std::string at = "participant " + p.id + ": ";
  core::checkField(std::isfinite(p.reaction_delay_s) && p.reaction_delay_s >= 0 && p.reaction_delay_s <= 2.0,
                   at + "reaction_delay", p.reaction_delay_s, "must be in [0, 2] s");
  core::checkField(
      std::isfinite(p.neuromuscular_lag_s) && p.neuromuscular_lag_s >= 0 && p.neuromuscular_lag_s <= 2.0,
      at + "neuromuscular_lag", p.neuromuscular_lag_s, "must be in [0, 2] s");
  core::checkField(std::isfinite(p.gain) && p.gain >= 0 && p.gain <= 10.0, at + "gain", p.gain,
                   "must be in [0, 10]");
  core::checkField(std::isfinite(p.remnant_std) && p.remnant_std >= 0 && p.remnant_std <= 1.0, at + "remnant",
                   p.remnant_std, "must be in [0, 1] (stick units)");
  core::checkField(std::isfinite(p.remnant_lag_s) && p.remnant_lag_s > 0 && p.remnant_lag_s <= 10.0,
                   at + "remnant_lag", p.remnant_lag_s, "must be in (0, 10] s");
  core::checkField(std::isfinite(p.haptic_yield) && p.haptic_yield >= 0 && p.haptic_yield <= 10.0,
                   at + "haptic_yield", p.haptic_yield, "must be in [0, 10] (stick deflection per unit cue)");
}

HumanOperatorPilot::HumanOperatorPilot(std::unique_ptr<Pilot> task, const OperatorParams& params,
                                       const vehicle::VehicleModel& model)
    : task_(std::move(task)), params_(params), model_(model), noise_(params.seed) {
  validate(params_);
  if (!task_) throw std::invalid_argument("operator: no task pilot");
}

PilotInfo HumanOperatorPilot::info() const {
  PilotInfo i = task_->info();
  i.type = "operator(" + i.type + ")";
  std::ostringstream m;
  m << "participant " << params_.id << ": delay " << params_.reaction_delay_s << " s, lag "
    << params_.neuromuscular_lag_s << " s, gain " << params_.gain << ", remnant " << params_.remnant_std
    << " (" << params_.remnant_lag_s << " s), seed " << params_.seed;
  if (params_.haptic_yield != OperatorParams{}.haptic_yield) m << ", haptic yield " << params_.haptic_yield;
  i.mapping = m.str();
  return i;
}

PilotSample HumanOperatorPilot::sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) {
  const PilotSample ideal = task_->sample(tick, t_s, state);
  const double hover = model_.mass_kg * model_.gravity_mps2;
  const vehicle::Command trim{0.0, 0.0, 0.0, hover};
  const auto& l = model_.limits;
  const std::array<double, 4> scale{l.max_tilt_rad, l.max_tilt_rad, l.max_yaw_rate_radps,
                                    0.5 * l.max_thrust_n};
  const std::array<double, 4> u{ideal.command.roll_rad / scale[0], ideal.command.pitch_rad / scale[1],
                                ideal.command.yaw_rate_radps / scale[2],
                                (ideal.command.thrust_n - trim.thrust_n) / scale[3]};
  history_.push_back({t_s, u});

  // The reaction delay: act on what the task asked for τ ago (before the start: its first wish).
  const double seen_t = t_s - params_.reaction_delay_s;
  while (history_.size() > 1 && history_[1].t_s <= seen_t + 1e-9) history_.pop_front();
  const std::array<double, 4>& delayed = history_.front().u;

  const double dt = started_ ? t_s - last_t_s_ : 0.0;
  const double a_nm =
      params_.neuromuscular_lag_s > 0 ? 1.0 - std::exp(-dt / params_.neuromuscular_lag_s) : 1.0;
  const double a_r = std::exp(-dt / params_.remnant_lag_s);
  std::array<double, 4> stick{};
  for (std::size_t i = 0; i < 4; ++i) {
    // A non-finite cue is no cue (the haptics component never sends one; a hand must not go NaN).
    const double felt = std::isfinite(felt_[i]) ? felt_[i] : 0.0;
    const double target = params_.gain * delayed[i] + params_.haptic_yield * felt;
    if (!started_) {
      lagged_[i] = target;  // the hand starts where the task's first wish is, at rest
      remnant_[i] = params_.remnant_std * noise_.normal();
    } else {
      // Exact for the input held since the last tick (zero-order hold): a step seen at t moves the hand
      // only after t, so the delay is exactly the reaction delay.
      lagged_[i] = params_.neuromuscular_lag_s > 0 ? lagged_[i] + a_nm * (held_[i] - lagged_[i]) : target;
      // First-order (Ornstein-Uhlenbeck) remnant with stationary std remnant_std, exact for the step dt.
      remnant_[i] = a_r * remnant_[i] + std::sqrt(1.0 - a_r * a_r) * params_.remnant_std * noise_.normal();
    }
    held_[i] = target;
    stick[i] = std::clamp(lagged_[i] + remnant_[i], -1.0, 1.0);
  }
  started_ = true;
  last_t_s_ = t_s;

  PilotSample out;
  out.connected = ideal.connected;
  out.command = {stick[0] * scale[0], stick[1] * scale[1], stick[2] * scale[2],
                 trim.thrust_n + stick[3] * scale[3]};
  out.command = vehicle::clampCommand(out.command, l);
  out.raw = normalised(out.command, l);
  return out;
}

}  // namespace pav::input

#include "vehicle/command.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pav::vehicle {
namespace {

// NaN has no meaningful clamp (std::clamp returns it unchanged), so it is
// replaced by 0 here: level attitude and zero yaw rate are the safe setpoint.
// For thrust 0 is not safe in the air, but the hover thrust is not known at
// this level; a NaN thrust is a bug upstream and 0 at least cannot climb away.
// +/-inf clamps to the nearer limit like any other out-of-range value.
double clampChannel(double value, double lo, double hi) {
  if (std::isnan(value)) {
    return 0.0;
  }
  return std::clamp(value, lo, hi);
}

// A NaN input channel counts as "no contribution" so a failed avoidance
// channel becomes a zero correction instead of poisoning the pilot's command.
double finiteOrZero(double value) {
  return std::isnan(value) ? 0.0 : value;
}

}  // namespace

Command clampCommand(const Command& c, const CommandLimits& limits) {
  assert(limits.max_tilt_rad >= 0.0 && limits.max_yaw_rate_radps >= 0.0 && limits.max_thrust_n >= 0.0);
  Command out;
  out.roll_rad = clampChannel(c.roll_rad, -limits.max_tilt_rad, limits.max_tilt_rad);
  out.pitch_rad = clampChannel(c.pitch_rad, -limits.max_tilt_rad, limits.max_tilt_rad);
  out.yaw_rate_radps = clampChannel(c.yaw_rate_radps, -limits.max_yaw_rate_radps, limits.max_yaw_rate_radps);
  out.thrust_n = clampChannel(c.thrust_n, 0.0, limits.max_thrust_n);
  return out;
}

Command sumCommands(const Command& pilot, const Command& avoidance, const CommandLimits& limits) {
  Command sum;
  sum.roll_rad = finiteOrZero(pilot.roll_rad) + finiteOrZero(avoidance.roll_rad);
  sum.pitch_rad = finiteOrZero(pilot.pitch_rad) + finiteOrZero(avoidance.pitch_rad);
  sum.yaw_rate_radps = finiteOrZero(pilot.yaw_rate_radps) + finiteOrZero(avoidance.yaw_rate_radps);
  sum.thrust_n = finiteOrZero(pilot.thrust_n) + finiteOrZero(avoidance.thrust_n);
  // inf + (-inf) is NaN again; clampCommand maps it to 0.
  return clampCommand(sum, limits);
}

}  // namespace pav::vehicle

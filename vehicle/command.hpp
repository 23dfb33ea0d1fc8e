// Vehicle command: what a pilot, the avoidance converter and their sum speak.
//
// Sign convention (REP-103: body FLU, world ENU). roll and pitch are the
// Euler angles of R_WB (intrinsic Z-Y-X: yaw, then pitch about the new +y,
// then roll about the new +x):
//   roll  > 0: right side down  -> the vehicle accelerates toward -y (right)
//   pitch > 0: nose down        -> the vehicle accelerates toward +x (forward)
// This matches a stick: right stick pushed forward = +pitch, pushed right =
// +roll. thrust_n is the collective thrust along body +z in newtons.
#pragma once

#include "core/units.hpp"

namespace pav::vehicle {

/// A setpoint for the attitude/thrust controller.
struct Command {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rate_radps = 0.0;
  double thrust_n = 0.0;
};

/// What the controller accepts; the sum of pilot and avoidance is clamped to it.
struct CommandLimits {
  double max_tilt_rad = 0.7853981633974483;  // 45 deg, the paper's max roll/pitch
  double max_yaw_rate_radps = core::kPi;
  double max_thrust_n = 78.45;  // 2 m g for the paper's 4 kg vehicle, see docs/vehicle.md
};

/// Clamps each channel of a command to the limits (thrust to [0, max]).
Command clampCommand(const Command& c, const CommandLimits& limits);

/// The paper's vehicle-control block: the sum of pilot and avoidance, clamped.
Command sumCommands(const Command& pilot, const Command& avoidance, const CommandLimits& limits);

}  // namespace pav::vehicle

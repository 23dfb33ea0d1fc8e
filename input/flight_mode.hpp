// Assisted flight modes for a person's sticks, after PX4's Altitude and Position modes: the throttle stick
// commands a climb rate (centred: hold the altitude), and in position mode the roll/pitch stick commands a
// horizontal velocity in the heading frame (centred: brake and hold still). Manual is the raw mode: the stick
// is attitude and a centred throttle is hover thrust. Pure: the pilot's own state and the vehicle state it
// observes in, a command out (no SDL, no clock), so the keyboard and a pad share it and tests fly it
// directly.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::input {

enum class FlightMode { kManual, kAltitude, kPosition };

/// "manual", "altitude", "position".
const char* flightModeName(FlightMode mode);
/// The mode a name gives (also "raw" and "acro" for manual); false for anything else.
bool flightModeFromName(const std::string& name, FlightMode& mode);
/// manual -> altitude -> position -> manual (the keyboard's M key).
FlightMode nextFlightMode(FlightMode mode);

struct FlightModeParams {
  double max_climb_mps = 1.5;            // full throttle stick up (down: the same, descending)
  double climb_gain_per_s = 3.0;         // vertical acceleration per m/s of climb-rate error
  double altitude_gain_per_s = 1.2;      // climb rate per m of altitude error while holding
  double capture_climb_mps = 0.25;       // the hold's altitude is taken once |vz| has fallen under this
  double max_vertical_accel_mps2 = 4.0;  // the hold's authority, up and down
  double max_speed_mps = 4.0;            // position mode: full roll/pitch stick
  double speed_gain_rad_per_mps = 0.12;  // position mode: tilt per m/s of velocity error
  double max_tilt_rad = 0.35;            // position mode: the tilt it commands at most (20 deg)
};

/// What a mode remembers between ticks.
struct FlightModeState {
  std::optional<double> hold_z_m;  // the altitude held while the throttle stick is centred
};

/// One tick: shaped sticks [roll, pitch, yaw, throttle] in [-1, 1] (input/stick.hpp), the manual command
/// they give (stickCommand) and the observed state to the command flown. Manual returns `manual`. The
/// altitude modes' thrust is tilt-compensated hover thrust plus the climb-rate loop; throttle travel under
/// 5 % counts as centred. Never throws (a non-finite state gives the manual command).
vehicle::Command flightModeCommand(FlightMode mode, const std::array<double, 4>& shaped,
                                   const vehicle::Command& manual, const vehicle::VehicleState& state,
                                   const FlightModeParams& params, const vehicle::VehicleModel& model,
                                   FlightModeState& memory);

}  // namespace pav::input

// The pilot interface: every pilot source (scripted, gamepad, replay) gives
// one sample per control tick.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "input/flight_mode.hpp"
#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::input {

/// What a pilot produced at one control tick.
struct PilotSample {
  vehicle::Command command;  // shaped: what goes to the summing block
  // Raw stick axes [roll, pitch, yaw, throttle] in [-1, 1] before deadzone and expo; scripted pilots
  // report their command normalised by the vehicle limits. A replay pilot feeds these back.
  std::array<double, 4> raw{0.0, 0.0, 0.0, 0.0};
  bool connected = true;  // false: no input this tick (device gone); the loop holds a level hover
};

/// What the session header records about a pilot source.
struct PilotInfo {
  std::string type;         // "cruise", "joystick", "script", "replay", ...
  std::string device_name;  // input device, empty for scripted pilots
  std::string device_guid;
  std::string mapping;  // SDL mapping string or axis map in use
};

class Pilot {
 public:
  virtual ~Pilot() = default;
  /// One control tick: time and the vehicle state the pilot observes. Never throws.
  virtual PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) = 0;
  /// What the session header says about the pilot.
  virtual PilotInfo info() const = 0;
  /// A haptic cue's force on the stick, per channel [roll, pitch, yaw, throttle] in full-scale units, felt
  /// from this control tick on (the haptics component calls it before sample()). A pilot without a hand
  /// (scripts, replays; a real person feels the device instead) ignores it.
  virtual void feel(const std::array<double, 4>& stick_force) { (void)stick_force; }
  /// The assisted flight mode flown now (input/flight_mode.hpp); none: this pilot has no modes (a script,
  /// the cruise pilot, fly --pilot replay's recorded commands).
  virtual std::optional<FlightMode> flightMode() const { return std::nullopt; }
  /// Flies `mode` from this tick on (the runner calls it for the M key, a pad button or a replay's recorded
  /// switch; it records the event). False: this pilot has no modes, nothing changed.
  virtual bool setFlightMode(FlightMode mode) {
    (void)mode;
    return false;
  }
};

}  // namespace pav::input

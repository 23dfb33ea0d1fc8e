// A pilot at the keyboard (fly --pilot keyboard, with the live view's window focused): mode-2-like keys that
// move four virtual sticks at a rate and let them spring back to centre, read from the window's key events
// through the session's one SDL event pump, flown through an assisted flight mode (input/flight_mode.hpp:
// altitude hold by default; the live view's M key asks the runner to cycle manual / altitude / position,
// which records the switch). Recorded like a pad: the raw stick values and the command flown in every frame
// (docs/input.md). SDL's types stay in keyboard_pilot.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "input/flight_mode.hpp"
#include "input/pilot.hpp"
#include "input/sdl_events.hpp"
#include "input/stick.hpp"

namespace pav::input {

/// Which keys move which stick: left stick W/S (throttle up/down) and A/D (yaw left/right), right stick the
/// arrows (up/down: pitch forward/back, left/right: roll). Rates in full deflections per second.
struct KeyboardConfig {
  double rate_per_s = 2.5;    // a held key moves its stick this fast toward the stop
  double centre_per_s = 4.0;  // a released stick springs back to centre this fast
  StickShaping shaping = keyboardShaping();
  // The throttle keys command a climb rate and a centred throttle holds the altitude: a tap or the assist's
  // lift leaves no lasting climb. kManual flies the raw sticks (fly --keyboard-mode manual).
  FlightMode mode = FlightMode::kAltitude;
  FlightModeParams mode_params;
  static StickShaping keyboardShaping();  // no inversion or deadzone (keys have no noise), mild expo
};

/// The stick values the keys give: pure, so the keys' dynamics are tested without SDL. held[c] is -1, 0 or
/// +1 per channel (both keys of a channel held: 0).
std::array<double, 4> keyboardSticks(const std::array<double, 4>& sticks, const std::array<int, 4>& held,
                                     double dt_s, const KeyboardConfig& config);

class KeyboardPilot final : public Pilot {
 public:
  /// Subscribes to the pump's keyboard events (and the window's focus: keys held when it is lost are
  /// released). `pump` must outlive the pilot.
  KeyboardPilot(SdlEventPump& pump, const KeyboardConfig& config, const vehicle::VehicleModel& model);
  ~KeyboardPilot() override;
  KeyboardPilot(const KeyboardPilot&) = delete;
  KeyboardPilot& operator=(const KeyboardPilot&) = delete;

  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  /// type "keyboard"; device "keyboard"; mapping: the keys, rates, shaping and the flight mode it started in.
  PilotInfo info() const override;
  /// The flight mode now (the M key cycles it while flying, through the runner).
  FlightMode mode() const;
  std::optional<FlightMode> flightMode() const override { return mode(); }
  /// Always true: the keyboard flies every mode (the mode's memory starts afresh).
  bool setFlightMode(FlightMode mode) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::input

// Gamepads and joysticks through SDL2, headless: no window, no video driver,
// background events allowed. SDL's types stay in joystick.cpp.
//
// A device SDL knows a mapping for (its built-in database, the mapping files
// given, in order) is read through the GameController API, so every pad
// reports the same named axes; any other device falls back to the raw
// joystick API with a configurable axis map. Unplugging the device makes
// sample() report connected = false (the session loop levels off and holds);
// the same device (same GUID) plugged back in resumes control.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "input/flight_mode.hpp"
#include "input/pilot.hpp"
#include "input/sdl_events.hpp"
#include "input/stick.hpp"

namespace pav::input {

/// The GameController API's axes, numbered as SDL numbers them.
enum GamepadAxis : int {
  kLeftX = 0,
  kLeftY = 1,
  kRightX = 2,
  kRightY = 3,
  kLeftTrigger = 4,
  kRightTrigger = 5
};

/// Which device axis drives which channel [roll, pitch, yaw, throttle], and how it is shaped.
struct JoystickConfig {
  int mode = 2;  // 2: left stick throttle + yaw, right stick pitch + roll; 1: left pitch + yaw, right
                 // throttle + roll
  std::array<int, 4> controller_axes{kRightX, kRightY, kLeftX, kLeftY};  // GamepadAxis per channel
  std::array<int, 4> raw_axes{2, 3, 0,
                              1};  // raw joystick axis number per channel (devices without a mapping)
  StickShaping shaping;
  // The assisted flight mode (input/flight_mode.hpp): a pad flies manual unless asked (fly --flight-mode).
  FlightMode flight_mode = FlightMode::kManual;
  FlightModeParams mode_params;
};

/// The axis assignment and stick pairs of mode 1 or 2; throws std::invalid_argument for another mode.
JoystickConfig modeDefaults(int mode);

/// Throws std::invalid_argument naming the field and value if the configuration is unusable.
void validate(const JoystickConfig& config);

/// The SDL name of a gamepad axis ("leftx", ...); -1 for an unknown name.
int gamepadAxisFromName(const std::string& name);
std::string gamepadAxisName(int axis);

/// Checks one line of an SDL mapping file ("GUID,name,key:binding,...,platform:P,"). Returns an empty
/// string if it is good, blank or a comment; otherwise what is wrong, quoting the offending element.
std::string checkMappingLine(const std::string& line);

/// What `pavtrainer devices` lists.
struct DeviceInfo {
  int index = 0;
  std::string name, guid;
  bool game_controller = false;  // SDL has a mapping for it
  std::string mapping;           // the SDL mapping string, empty without one
  int axes = 0, buttons = 0, hats = 0;
};

/// The devices connected now, after loading the mapping files. Throws std::invalid_argument naming file,
/// line and element for a malformed mapping, std::runtime_error if SDL cannot start.
std::vector<DeviceInfo> listDevices(const std::vector<std::string>& mapping_files);

/// A pad or stick read through SDL. It never takes events off SDL's queue: it subscribes to the pump's pad
/// events (hot-plug), and whoever owns the pump calls pump.pump() before each sample() (the session loop's
/// trainer::PumpSdlEvents component, at stage 0 of each control tick), which also refreshes the axes SDL
/// reports.
class JoystickPilot : public Pilot {
 public:
  /// Opens device `index` (an SDL device index, as `pavtrainer devices` lists them). `pump` must outlive the
  /// pilot. Throws std::invalid_argument for a malformed mapping file, a bad config or no such device (the
  /// message lists what is connected).
  JoystickPilot(SdlEventPump& pump, const JoystickConfig& config, int index,
                const std::vector<std::string>& mapping_files, const vehicle::VehicleModel& model);
  ~JoystickPilot() override;
  JoystickPilot(const JoystickPilot&) = delete;
  JoystickPilot& operator=(const JoystickPilot&) = delete;

  /// Checks the device is attached (reopens it by GUID if it came back), reads the axes and shapes them.
  /// Never throws.
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  /// type "joystick"; mapping: the SDL mapping (or the raw axis map), the axis assignment and the shaping.
  PilotInfo info() const override;
  /// The flight mode now: the config's flight_mode, then as switched (the live view's pad button).
  std::optional<FlightMode> flightMode() const override;
  bool setFlightMode(FlightMode mode) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::input

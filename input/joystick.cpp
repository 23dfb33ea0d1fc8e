#include "input/joystick.hpp"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "input/sdl_device.hpp"

namespace pav::input {
namespace {

constexpr const char* kAxisNames[6] = {"leftx", "lefty", "rightx", "righty", "lefttrigger", "righttrigger"};
constexpr const char* kChannelNames[4] = {"roll", "pitch", "yaw", "throttle"};
constexpr Uint32 kSubsystems = SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS;

// One reference on SDL's input subsystems (SDL counts them), set up for headless use.
class SdlInput {
 public:
  SdlInput() {
    // Sessions run without a window: never drop stick events for lack of focus.
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    // Ctrl-C belongs to the trainer (it ends the session cleanly), not to SDL's quit event.
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    if (SDL_InitSubSystem(kSubsystems) != 0) {
      throw std::runtime_error(std::string("SDL could not start its joystick subsystem: ") + SDL_GetError());
    }
  }
  ~SdlInput() { SDL_QuitSubSystem(kSubsystems); }
  SdlInput(const SdlInput&) = delete;
  SdlInput& operator=(const SdlInput&) = delete;
};

std::string guidString(SDL_JoystickGUID guid) {
  char buf[33];
  SDL_JoystickGetGUIDString(guid, buf, sizeof buf);
  return buf;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// Loads every line of a mapping file into SDL, checked first: SDL itself skips bad lines silently.
void loadMappingFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the mapping file");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string text = trim(line);
    const std::string problem = checkMappingLine(text);
    if (!problem.empty()) throw std::invalid_argument(path + ": line " + std::to_string(n) + ": " + problem);
    if (text.empty() || text[0] == '#') continue;
    const auto p = text.find("platform:");
    if (p != std::string::npos) {
      const std::string platform = text.substr(p + 9, text.find(',', p) - p - 9);
      if (platform != SDL_GetPlatform()) continue;  // a mapping for another OS: valid, not ours
    }
    if (SDL_GameControllerAddMapping(text.c_str()) < 0) {
      throw std::invalid_argument(path + ": line " + std::to_string(n) +
                                  ": SDL rejected the mapping: " + SDL_GetError());
    }
  }
}

std::string connectedList() {
  const int n = SDL_NumJoysticks();
  std::ostringstream o;
  o << n << " connected";
  for (int i = 0; i < n; ++i) {
    const char* name = SDL_JoystickNameForIndex(i);
    o << (i == 0 ? ": " : ", ") << i << " \"" << (name ? name : "?") << "\"";
  }
  return o.str();
}

double axisValue(Sint16 v) {
  return std::clamp(static_cast<double>(v) / 32767.0, -1.0, 1.0);
}

}  // namespace

JoystickConfig modeDefaults(int mode) {
  JoystickConfig c;
  c.mode = mode;
  if (mode == 2) return c;
  if (mode != 1) core::rejectField("mode", std::to_string(mode), "must be 1 or 2");
  c.controller_axes = {kRightX, kLeftY, kLeftX, kRightY};
  c.raw_axes = {2, 1, 0, 3};
  c.shaping.sticks = {{{kRoll, kThrottle}, {kYaw, kPitch}}};
  return c;
}

void validate(const JoystickConfig& c) {
  if (c.mode != 1 && c.mode != 2) core::rejectField("mode", std::to_string(c.mode), "must be 1 or 2");
  for (int i = 0; i < 4; ++i) {
    const int a = c.controller_axes[static_cast<std::size_t>(i)];
    if (a < 0 || a > 5) {
      core::rejectField(std::string("axes.") + kChannelNames[i], std::to_string(a),
                        "must be a gamepad axis (leftx, lefty, rightx, righty, lefttrigger, righttrigger)");
    }
    const int r = c.raw_axes[static_cast<std::size_t>(i)];
    if (r < 0 || r > 63) {
      core::rejectField(std::string("raw_axes.") + kChannelNames[i], std::to_string(r),
                        "must be an axis number in [0, 63]");
    }
  }
  validate(c.shaping);
}

int gamepadAxisFromName(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kAxisNames[i]) return i;
  }
  return -1;
}

std::string gamepadAxisName(int axis) {
  return axis >= 0 && axis < 6 ? kAxisNames[axis] : "?";
}

std::string checkMappingLine(const std::string& raw_line) {
  const std::string line = trim(raw_line);
  if (line.empty() || line[0] == '#') return "";
  std::vector<std::string> parts;
  std::stringstream ss(line);
  for (std::string p; std::getline(ss, p, ',');) parts.push_back(p);
  if (parts.size() < 3) return "mapping = '" + line + "': must be GUID,name,key:binding,...";
  static const std::regex guid_re("^[0-9a-fA-F]{32}$");
  if (!std::regex_match(parts[0], guid_re) && parts[0] != "xinput") {
    return "guid = '" + parts[0] + "': must be 32 hexadecimal digits";
  }
  if (trim(parts[1]).empty()) return "name = '': must not be empty";
  // A line for another platform is valid and skipped, as SDL skips it: its controls are that platform's
  // business (and SDL versions there may know more of them).
  for (std::size_t i = 2; i < parts.size(); ++i) {
    if (parts[i].rfind("platform:", 0) == 0 && parts[i].substr(9) != "Linux") return "";
  }
  static const std::regex key_re(
      "^[+-]?(a|b|x|y|back|guide|start|leftstick|rightstick|leftshoulder|rightshoulder|dpup|dpdown|dpleft|"
      "dpright|"
      "misc1|paddle[1-4]|touchpad|leftx|lefty|rightx|righty|lefttrigger|righttrigger)$");
  // A hat binding hN.M names one direction bit of hat N: 1 up, 2 right, 4 down, 8 left (SDL_HAT_*).
  static const std::regex binding_re("^([+-]?a[0-9]+~?|b[0-9]+|h[0-9]+\\.(1|2|4|8))$");
  int bindings = 0;
  for (std::size_t i = 2; i < parts.size(); ++i) {
    const std::string& e = parts[i];
    if (e.empty()) continue;  // the customary trailing comma
    const auto colon = e.find(':');
    if (colon == std::string::npos) return "element '" + e + "': must be key:value";
    const std::string key = e.substr(0, colon), value = e.substr(colon + 1);
    if (key == "platform" || key == "hint" || key.rfind("sdk", 0) == 0) continue;
    if (key == "crc") {
      static const std::regex crc_re("^[0-9a-fA-F]{4}$");
      if (!std::regex_match(value, crc_re)) return "element '" + e + "': crc must be 4 hexadecimal digits";
      continue;
    }
    if (!std::regex_match(key, key_re)) return "element '" + e + "': unknown control '" + key + "'";
    if (!std::regex_match(value, binding_re)) {
      return "element '" + e + "': binding '" + value +
             "' must be aN, +aN, -aN, aN~, bN or hN.M (M: 1, 2, 4 or 8)";
    }
    ++bindings;
  }
  if (bindings == 0) return "mapping = '" + line + "': binds no control";
  return "";
}

std::vector<DeviceInfo> listDevices(const std::vector<std::string>& mapping_files) {
  SdlInput sdl;
  for (const auto& f : mapping_files) loadMappingFile(f);
  SDL_PumpEvents();
  std::vector<DeviceInfo> out;
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    DeviceInfo d;
    d.index = i;
    const char* name = SDL_JoystickNameForIndex(i);
    d.name = name ? name : "";
    d.guid = guidString(SDL_JoystickGetDeviceGUID(i));
    d.game_controller = SDL_IsGameController(i) == SDL_TRUE;
    if (char* m = SDL_GameControllerMappingForDeviceIndex(i)) {
      d.mapping = m;
      SDL_free(m);
    }
    if (SDL_Joystick* js = SDL_JoystickOpen(i)) {
      d.axes = SDL_JoystickNumAxes(js);
      d.buttons = SDL_JoystickNumButtons(js);
      d.hats = SDL_JoystickNumHats(js);
      SDL_JoystickClose(js);
    }
    out.push_back(d);
  }
  return out;
}

struct JoystickPilot::Impl : SdlDevice {
  SdlInput sdl;
  SdlEventPump::Subscription events;  // after sdl: unsubscribed before SDL's joystick subsystem goes
  JoystickConfig config;
  vehicle::VehicleModel model;
  std::string name, guid, mapping;
  FlightMode mode = FlightMode::kManual;
  FlightModeState mode_state;

  // Hot-plug: the pump hands us SDL's device events; a device with our GUID coming back is ours again.
  void onEvent(const SDL_Event& e) {
    if (e.type == SDL_JOYDEVICEREMOVED && e.jdevice.which == instance) close();
  }

  // Reads no events (the pump did): checks the device is still there, else looks for it.
  void refresh() {
    if (instance >= 0 && !SDL_JoystickGetAttached(stick)) close();  // removed without an event reaching us
    if (instance < 0) {
      for (int i = 0; i < SDL_NumJoysticks(); ++i) {
        if (guidString(SDL_JoystickGetDeviceGUID(i)) == guid && open(i)) break;
      }
    }
  }

  std::array<double, 4> read() const {
    std::array<double, 4> raw{};
    for (std::size_t i = 0; i < 4; ++i) {
      raw[i] = pad ? axisValue(SDL_GameControllerGetAxis(
                         pad, static_cast<SDL_GameControllerAxis>(config.controller_axes[i])))
                   : axisValue(SDL_JoystickGetAxis(stick, config.raw_axes[i]));
    }
    return raw;
  }
};

JoystickPilot::JoystickPilot(SdlEventPump& pump, const JoystickConfig& config, int index,
                             const std::vector<std::string>& mapping_files,
                             const vehicle::VehicleModel& model)
    : impl_(std::make_unique<Impl>()) {
  validate(config);
  impl_->events =
      pump.subscribe({SdlEvents::kPads}, [impl = impl_.get()](const SDL_Event& e) { impl->onEvent(e); });
  impl_->config = config;
  impl_->mode = config.flight_mode;
  impl_->model = model;
  for (const auto& f : mapping_files) loadMappingFile(f);
  SDL_PumpEvents();
  if (index < 0 || index >= SDL_NumJoysticks()) {
    throw std::invalid_argument("joystick:" + std::to_string(index) + ": no such device (" + connectedList() +
                                "; see pavtrainer devices)");
  }
  if (!impl_->open(index)) {
    throw std::invalid_argument("joystick:" + std::to_string(index) +
                                ": cannot open the device: " + SDL_GetError());
  }
  const char* name = SDL_JoystickName(impl_->stick);
  impl_->name = name ? name : "";
  impl_->guid = guidString(SDL_JoystickGetGUID(impl_->stick));
  std::ostringstream m;
  if (impl_->pad) {
    char* text = SDL_GameControllerMapping(impl_->pad);
    m << (text ? text : "") << " | axes";
    SDL_free(text);
    for (int i = 0; i < 4; ++i) {
      m << " " << kChannelNames[i] << "="
        << gamepadAxisName(config.controller_axes[static_cast<std::size_t>(i)]);
    }
  } else {
    const int n_axes = SDL_JoystickNumAxes(impl_->stick);
    m << "raw joystick (no mapping) | axes";
    for (int i = 0; i < 4; ++i) {
      const int a = config.raw_axes[static_cast<std::size_t>(i)];
      if (a >= n_axes) {
        core::rejectField(std::string("raw_axes.") + kChannelNames[i], std::to_string(a),
                          "the device \"" + impl_->name + "\" has " + std::to_string(n_axes) + " axes");
      }
      m << " " << kChannelNames[i] << "=a" << a;
    }
  }
  m << " | mode " << config.mode << " | " << describe(config.shaping);
  impl_->mapping = m.str();
}

JoystickPilot::~JoystickPilot() {
  impl_->close();
}

PilotSample JoystickPilot::sample(std::int64_t, double, const vehicle::VehicleState& state) {
  impl_->refresh();
  PilotSample out;
  if (impl_->instance < 0) {
    out.connected = false;  // raw stays zero: no input, not the last one
    return out;
  }
  out.raw = impl_->read();
  const auto& c = impl_->config;
  const auto shaped = shapeAxes(out.raw, c.shaping);
  const auto manual =
      stickCommand(shaped, c.shaping, impl_->model.limits, impl_->model.mass_kg * impl_->model.gravity_mps2);
  out.command =
      flightModeCommand(impl_->mode, shaped, manual, state, c.mode_params, impl_->model, impl_->mode_state);
  return out;
}

PilotInfo JoystickPilot::info() const {
  return {"joystick", impl_->name, impl_->guid, impl_->mapping};
}

std::optional<FlightMode> JoystickPilot::flightMode() const {
  return impl_->mode;
}

bool JoystickPilot::setFlightMode(FlightMode mode) {
  impl_->mode = mode;
  impl_->mode_state = {};
  return true;
}

}  // namespace pav::input

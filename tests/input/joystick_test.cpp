// The SDL path with virtual devices (SDL_JoystickAttachVirtualEx): no hardware, no window, no video driver.
#include "input/joystick.hpp"

#include <SDL.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>

#include "input/sdl_events.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

using namespace pav::input;

namespace {

// The test's own reference on SDL's joystick subsystem: it owns the virtual devices.
struct Sdl {
  Sdl() {
    // No video subsystem is ever started; make sure a CI's display settings cannot matter either way.
    ::unsetenv("SDL_VIDEODRIVER");
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    REQUIRE(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS) == 0);
  }
  ~Sdl() { SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS); }
};

// A virtual device and the test's handle on it, to move its sticks.
class VirtualPad {
 public:
  explicit VirtualPad(SDL_JoystickType type, const char* name = "PAV Virtual Pad", Uint16 axes = 6) {
    SDL_VirtualJoystickDesc d;
    SDL_zero(d);
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = static_cast<Uint16>(type);
    d.naxes = axes;
    d.nbuttons = 11;
    d.vendor_id = 0x1209;  // pid.codes' test range
    d.product_id = 0x0001;
    d.name = name;
    desc_ = d;
    attach();
  }
  ~VirtualPad() {
    if (index_ >= 0) detach();
  }
  void attach() {
    index_ = SDL_JoystickAttachVirtualEx(&desc_);
    REQUIRE(index_ >= 0);
    js_ = SDL_JoystickOpen(index_);
    REQUIRE(js_ != nullptr);
  }
  void detach() {
    SDL_JoystickClose(js_);
    js_ = nullptr;
    REQUIRE(SDL_JoystickDetachVirtual(index_) == 0);
    index_ = -1;
  }
  void axis(int a, double v) { SDL_JoystickSetVirtualAxis(js_, a, static_cast<Sint16>(v * 32767.0)); }
  int index() const { return index_; }
  std::string guid() const {
    char buf[33];
    SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(index_), buf, sizeof buf);
    return buf;
  }

 private:
  SDL_VirtualJoystickDesc desc_;
  int index_ = -1;
  SDL_Joystick* js_ = nullptr;
};

std::string tempFile(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / ("pav_joystick_test_" + std::to_string(::getpid()) + name);
  std::ofstream(path) << text;
  return path.string();
}

const pav::vehicle::VehicleModel kModel;
const double kHover = kModel.mass_kg * kModel.gravity_mps2;

}  // namespace

TEST_CASE("mapping lines: good, blank and comment lines pass, bad ones say what is wrong", "[unit]") {
  CHECK(checkMappingLine("").empty());
  CHECK(checkMappingLine("# a comment").empty());
  CHECK(checkMappingLine("030000005e0400008e02000010010000,Xbox 360,a:b0,leftx:a0,lefty:a1,dpup:h0.1,"
                         "righttrigger:a5~,-leftx:-a0,platform:Linux,")
            .empty());
  CHECK_THAT(checkMappingLine("0300,Pad,a:b0"), Catch::Contains("guid = '0300'"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,Pad"), Catch::Contains("GUID,name"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,Pad,a:q7"), Catch::Contains("'a:q7'"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,Pad,wings:b0"),
             Catch::Contains("unknown control"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,Pad,leftx"), Catch::Contains("key:value"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,,a:b0"), Catch::Contains("name"));
  CHECK_THAT(checkMappingLine("030000005e0400008e02000010010000,Pad,platform:Linux"),
             Catch::Contains("binds no"));
}

TEST_CASE("the shipped mapping database is well formed", "[unit]") {
  std::ifstream in(PAV_SOURCE_DIR "/assets/input/gamecontrollerdb.txt");
  REQUIRE(in);
  int n = 0, lines = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    INFO("line " << n << ": " << line);
    REQUIRE(checkMappingLine(line).empty());
    if (!line.empty() && line[0] != '#') ++lines;
  }
  CHECK(lines >= 6);
}

TEST_CASE("mode defaults: mode 2 right stick pitch+roll, mode 1 right stick throttle+roll", "[unit]") {
  const auto m2 = modeDefaults(2);
  CHECK(m2.controller_axes == std::array<int, 4>{kRightX, kRightY, kLeftX, kLeftY});
  const auto m1 = modeDefaults(1);
  CHECK(m1.controller_axes == std::array<int, 4>{kRightX, kLeftY, kLeftX, kRightY});
  CHECK_NOTHROW(validate(m1));
  CHECK_THROWS_WITH(modeDefaults(3), Catch::Contains("mode = 3"));
  auto bad = m2;
  bad.controller_axes[kYaw] = 9;
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("axes.yaw = 9"));
}

TEST_CASE("a virtual gamepad: stick to shaped command through the GameController API", "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  VirtualPad pad(SDL_JOYSTICK_TYPE_GAMECONTROLLER);
  JoystickPilot pilot(pump, modeDefaults(2), pad.index(), {}, kModel);
  const auto info = pilot.info();
  CHECK(info.type == "joystick");
  CHECK(info.device_name == "PAV Virtual Pad");
  CHECK(info.device_guid == pad.guid());
  CHECK_THAT(info.mapping, Catch::Contains("rightx:a2") && Catch::Contains("roll=rightx"));

  const pav::vehicle::VehicleState s;
  pump.pump();
  auto rest = pilot.sample(0, 0.0, s);
  CHECK(rest.connected);
  CHECK(rest.command.pitch_rad == 0.0);
  CHECK(rest.command.thrust_n == Approx(kHover));

  pad.axis(kRightY, -1.0);  // right stick fully forward
  pad.axis(kRightX, 0.5);   // half right
  pad.axis(kLeftY, -0.6);   // left stick up: climb
  pump.pump();              // what the session's PumpSdlEvents component does at each control tick
  const auto s1 = pilot.sample(5, 0.005, s);  // read in the same tick the stick moved
  CHECK(s1.raw[kPitch] == Approx(-1.0));
  CHECK(s1.raw[kRoll] == Approx(0.5).margin(1e-4));
  CHECK(s1.command.pitch_rad == Approx(kModel.limits.max_tilt_rad));
  const auto expect = shapeCommand(s1.raw, StickShaping{}, kModel.limits, kHover);
  CHECK(s1.command.roll_rad == expect.roll_rad);
  CHECK(s1.command.thrust_n == expect.thrust_n);
  CHECK(s1.command.thrust_n > kHover);
}

TEST_CASE("a device without a mapping: raw joystick fallback with the configured axis map", "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  VirtualPad stick(SDL_JOYSTICK_TYPE_FLIGHT_STICK, "PAV Virtual Flight Stick", 4);
  auto config = modeDefaults(2);
  config.raw_axes = {0, 1, 3, 2};  // a flight stick: X roll, Y pitch, twist yaw, throttle lever on axis 2
  config.shaping.throttle = ThrottleMode::kAbsolute;
  JoystickPilot pilot(pump, config, stick.index(), {}, kModel);
  CHECK_THAT(pilot.info().mapping, Catch::StartsWith("raw joystick") && Catch::Contains("yaw=a3"));
  stick.axis(0, 1.0);
  stick.axis(3, -1.0);
  stick.axis(2, 1.0);  // lever pulled back (SDL +): inverted → zero thrust
  pump.pump();
  const auto s = pilot.sample(0, 0.0, {});
  CHECK(s.command.roll_rad == Approx(kModel.limits.max_tilt_rad));
  CHECK(s.command.yaw_rate_radps == Approx(-kModel.limits.max_yaw_rate_radps));
  CHECK(s.command.thrust_n == Approx(0.0).margin(1e-9));

  config.raw_axes[kYaw] = 7;  // the device has 4 axes
  CHECK_THROWS_WITH(JoystickPilot(pump, config, stick.index(), {}, kModel),
                    Catch::Contains("raw_axes.yaw = 7"));
}

TEST_CASE("a user mapping file turns an unknown device into a gamepad", "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  VirtualPad stick(SDL_JOYSTICK_TYPE_FLIGHT_STICK, "PAV Unmapped Pad", 4);
  // This pad's sticks are wired oddly: its right stick is on axes 0/1.
  const auto file =
      tempFile("map.txt", "# my pad\n" + stick.guid() +
                              ",PAV Unmapped Pad,a:b0,b:b1,rightx:a0,righty:a1,leftx:a2,lefty:a3,"
                              "platform:Linux,\n" +
                              stick.guid() + ",Other OS,a:b0,leftx:a0,platform:Mac OS X,\n");
  JoystickPilot pilot(pump, modeDefaults(2), stick.index(), {file}, kModel);
  CHECK_THAT(pilot.info().mapping, Catch::Contains(stick.guid()) && Catch::Contains("rightx:a0"));
  stick.axis(0, -1.0);
  pump.pump();
  CHECK(pilot.sample(0, 0.0, {}).command.roll_rad == Approx(-kModel.limits.max_tilt_rad));
  const auto devices = listDevices({file});
  REQUIRE(devices.size() == 1);
  CHECK(devices[0].game_controller);
  CHECK(devices[0].name == "PAV Unmapped Pad");
  CHECK(devices[0].axes == 4);
  std::filesystem::remove(file);
}

TEST_CASE("bad device input: unknown index, malformed mapping file", "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  VirtualPad pad(SDL_JOYSTICK_TYPE_GAMECONTROLLER);
  CHECK_THROWS_WITH(JoystickPilot(pump, modeDefaults(2), 3, {}, kModel),
                    Catch::Contains("joystick:3: no such device") && Catch::Contains("PAV Virtual Pad"));
  const auto file = tempFile("bad.txt", "# ok\n" + pad.guid() + ",Pad,a:b0,leftx:a0,\nnot a mapping\n");
  CHECK_THROWS_WITH(JoystickPilot(pump, modeDefaults(2), pad.index(), {file}, kModel),
                    Catch::Contains(file + ": line 3") && Catch::Contains("not a mapping"));
  CHECK_THROWS_WITH(listDevices({"/nonexistent.txt"}), Catch::Contains("/nonexistent.txt"));
  std::filesystem::remove(file);
}

TEST_CASE(
    "hot-plug in a session: stick flies the vehicle, unplug holds a hover, replug resumes, other "
    "subscribers of the pump get their events meanwhile",
    "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  // A window and a user-defined subsystem beside the pad: SDL has one queue, the pump hands each its own.
  const Uint32 user_type = SDL_RegisterEvents(1);
  REQUIRE(user_type != static_cast<Uint32>(-1));
  std::vector<double> user_seen, window_seen;
  std::int64_t pad_events = 0;
  auto user_sub = pump.subscribe({SdlEvents::kUser}, [&](const SDL_Event& e) {
    CHECK(e.type == user_type);
    user_seen.push_back(static_cast<double>(e.user.code) / 1000.0);
  });
  auto window_sub = pump.subscribe({SdlEvents::kWindow}, [&](const SDL_Event& e) {
    CHECK(e.type == SDL_WINDOWEVENT);
    window_seen.push_back(static_cast<double>(e.window.data1) / 1000.0);
  });
  auto pad_sub = pump.subscribe({SdlEvents::kPads}, [&](const SDL_Event& e) {
    CHECK(e.type >= SDL_JOYAXISMOTION);
    CHECK(e.type < SDL_FINGERDOWN);
    ++pad_events;
  });
  const auto push = [&](double t) {
    SDL_Event u;
    SDL_zero(u);
    u.type = user_type;
    u.user.code = static_cast<Sint32>(std::lround(t * 1000.0));
    REQUIRE(SDL_PushEvent(&u) == 1);
    SDL_Event w;
    SDL_zero(w);
    w.type = SDL_WINDOWEVENT;
    w.window.event = SDL_WINDOWEVENT_EXPOSED;
    w.window.data1 = u.user.code;
    REQUIRE(SDL_PushEvent(&w) == 1);
  };
  VirtualPad pad(SDL_JOYSTICK_TYPE_GAMECONTROLLER);
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.obstacles.clear();
  sc.initial_velocity_W.setZero();
  sc.duration_s = 6.0;
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::PointsSensor sensor(world);
  JoystickPilot pilot(pump, modeDefaults(2), pad.index(), {}, sc.vehicle);

  // A component stands in for the person: after each frame it moves the stick and pulls the cable; the other
  // subsystems' events arrive meanwhile (every 0.5 s, around the unplug and the replug too).
  std::vector<double> pushed;
  struct Person final : pav::trainer::SessionComponent {
    std::function<void(double)> act;
    void onFrame(const pav::recordings::Frame& f) override { act(f.t_s); }
  } person;
  person.act = [&](double t) {
    if (t == 0.0) pad.axis(kRightY, -0.6);  // push forward
    if (std::abs(t - 2.0) < 1e-9) pad.detach();
    if (std::abs(t - 4.0) < 1e-9) {
      pad.attach();
      pad.axis(kRightY, 0.6);  // pull back
    }
    if (std::abs(t * 2.0 - std::round(t * 2.0)) < 1e-9) {
      push(t);
      pushed.push_back(std::round(t * 2.0) / 2.0);
    }
  };
  pav::trainer::PumpSdlEvents pumping(pump);  // what fly does: the pump at stage 0 of each control tick
  pav::trainer::SessionComponent* const components[] = {&pumping, &person};
  const auto session = pav::trainer::runSession(sc, world, pilot, sensor, components);
  CHECK(session.input_device_name == "PAV Virtual Pad");
  CHECK(session.input_device_guid == pad.guid());

  std::vector<std::string> types;
  for (const auto& e : session.events) {
    if (e.type == "pilot_disconnect") CHECK(e.t_s == Approx(2.005));  // the first tick after the unplug
    if (e.type == "pilot_connect") CHECK(e.t_s == Approx(4.005));
    types.push_back(e.type);
  }
  CHECK(std::count(types.begin(), types.end(), "pilot_disconnect") == 1);
  CHECK(std::count(types.begin(), types.end(), "pilot_connect") == 1);

  const double q = static_cast<Sint16>(-0.6 * 32767.0) / 32767.0;  // what the 16-bit axis carries
  const double fwd = shapeCommand({0, q, 0, 0}, StickShaping{}, sc.vehicle.limits, kHover).pitch_rad;
  double v_at_unplug = 0.0;
  for (const auto& f : session.frames) {
    if (f.t_s > 0.0 && f.t_s <= 2.0) {
      REQUIRE(f.pilot_connected);
      REQUIRE(f.pilot.pitch_rad == Approx(fwd));  // the stick, shaped, is the command
      REQUIRE(f.pilot_raw[kPitch] == Approx(-0.6).margin(1e-4));
      v_at_unplug = f.v_WB_W.x();
    }
    if (f.t_s > 2.0 && f.t_s <= 4.0) {
      REQUIRE_FALSE(f.pilot_connected);
      REQUIRE(f.pilot.pitch_rad < fwd);  // never the frozen forward stick: the hold brakes
      REQUIRE(f.pilot_raw == std::array<double, 4>{0, 0, 0, 0});
    }
    if (f.t_s > 4.0) {
      REQUIRE(f.pilot_connected);
      REQUIRE(f.pilot.pitch_rad == Approx(-fwd));  // control resumed: the new stick position
    }
  }
  CHECK(v_at_unplug > 1.0);  // the stick flew it forward
  // Every event of the others arrived once, in order; the last one is still queued (pushed after the last
  // tick).
  pushed.pop_back();
  CHECK(user_seen == pushed);
  CHECK(window_seen == pushed);
  CHECK(pad_events >= 2);  // at least the unplug and the replug
  CHECK(pump.handler_errors() == 0);
  const auto at = [&](double t) { return session.frames[static_cast<std::size_t>(std::llround(t * 200))]; };
  CHECK(std::abs(at(3.99).v_WB_W.x()) < 0.5 * v_at_unplug);  // braking toward a hover while unplugged
  CHECK(at(6.0).v_WB_W.x() < at(4.0).v_WB_W.x() - 1.0);      // pulled back after the replug
}

TEST_CASE("the pilot never takes events off SDL's queue: the pump delivers what it left", "[functional]") {
  Sdl sdl;
  SdlEventPump pump;
  VirtualPad pad(SDL_JOYSTICK_TYPE_GAMECONTROLLER);
  JoystickPilot pilot(pump, modeDefaults(2), pad.index(), {}, kModel);
  int user_events = 0;
  auto sub = pump.subscribe({SdlEvents::kUser}, [&](const SDL_Event&) { ++user_events; });
  const Uint32 user_type = SDL_RegisterEvents(1);
  SDL_Event u;
  SDL_zero(u);
  u.type = user_type;
  REQUIRE(SDL_PushEvent(&u) == 1);
  pad.axis(kRightX, 1.0);
  for (int tick = 0; tick < 3; ++tick) (void)pilot.sample(tick, 0.005 * tick, {});
  SDL_Event peek;
  CHECK(SDL_PeepEvents(&peek, 1, SDL_PEEKEVENT, user_type, user_type) == 1);  // still queued
  pump.pump();
  CHECK(user_events == 1);
  CHECK(SDL_PeepEvents(&peek, 1, SDL_PEEKEVENT, SDL_FIRSTEVENT, SDL_LASTEVENT) ==
        0);                                                     // the pump drained it all
  CHECK(pilot.sample(3, 0.015, {}).raw[kRoll] == Approx(1.0));  // and refreshed the axes
}

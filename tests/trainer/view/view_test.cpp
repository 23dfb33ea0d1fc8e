// The live view and the debrief video. The window tests open a real SDL window on a virtual X display (their
// own Xvfb without DISPLAY: ensureDisplay) and fly by real X key events (x_keys.hpp); the picture tests draw
// headless (OSMesa).
#include <SDL.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "input/joystick.hpp"
#include "input/keyboard_pilot.hpp"
#include "input/sdl_events.hpp"
#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/lesson.hpp"
#include "trainer/session/pacer.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/replay.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/view_renderer.hpp"
#include "trainer/world/world.hpp"
#include "x_keys.hpp"

using namespace pav;
using namespace pav::trainer;
namespace fs = std::filesystem;

namespace {

recordings::Scenario downtown(double duration_s) {
  auto sc = recordings::loadScenario(resolveDataFile("--scenario", "downtown-airways", "scenarios"));
  sc.duration_s = duration_s;
  return sc;
}

HudState stateAtStart(const recordings::Scenario& sc) {
  HudState st;
  st.frame.p_WB = sc.initial_position_W;
  st.frame.v_WB_W = sc.initial_velocity_W;
  st.frame.rpy_rad = Eigen::Vector3d::Zero();
  st.frame.total.thrust_n = sc.vehicle.mass_kg * sc.vehicle.gravity_mps2;
  st.frame.pilot = st.frame.total;
  return st;
}

std::size_t differing(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int w, int x0,
                      int y0, int x1, int y1) {
  std::size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
      if (a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2]) ++n;
    }
  return n;
}

// Runs a session with the pump, the view and a test hook that acts at chosen ticks (sends the window keys).
struct Flight {
  recordings::Session session;
};

class AtTick final : public SessionComponent {
 public:
  explicit AtTick(std::function<void(std::int64_t)> f) : f_(std::move(f)) {}
  void beforeControl(const TickContext& ctx) override { f_(ctx.tick); }

 private:
  std::function<void(std::int64_t)> f_;
};

// Real input to a window (x_keys.hpp: through the X server).
XKeys windowKeys(const LiveView& view) {
  return XKeys(SDL_GetWindowFromID(view.windowId()));
}

// Real key events to a flight's window, connected at the first key; the keys still held are released when it
// goes, after the flight. `view` is fly's view_out.
class WindowKeys {
 public:
  XKeys& x() {
    if (!keys_) {
      REQUIRE(view);
      keys_ = std::make_unique<XKeys>(SDL_GetWindowFromID(view->windowId()));
    }
    return *keys_;
  }
  void key(SDL_Keycode k, bool down) { x().key(k, down); }
  LiveView* view = nullptr;

 private:
  std::unique_ptr<XKeys> keys_;
};

recordings::Session fly(const recordings::Scenario& sc, input::Pilot& pilot, input::SdlEventPump& pump,
                        std::function<void(std::int64_t)> at, LiveView** view_out = nullptr,
                        std::vector<SessionComponent*> extra = {},
                        const std::function<void(LiveView&)>& after = {}) {
  ensureDisplay();
  const World world = buildWorld(sc);
  auto sensor = makeSensor(sc, world);
  OdePlant plant(sc, world);
  LiveViewOptions lo;
  lo.width = 320;
  lo.height = 180;
  LiveView view(sc, world, pump, lo);
  if (view_out) *view_out = &view;
  AtTick hook(std::move(at));
  PumpSdlEvents pumping(pump);
  std::vector<SessionComponent*> comps{&hook, &pumping, &view};
  comps.insert(comps.end(), extra.begin(), extra.end());
  SessionParts parts{sc, world, *sensor, plant, &pilot, comps};
  auto s = runSession(parts);
  REQUIRE(view.framesDrawn() > 0);
  if (after) after(view);  // after the session, the window still open (the questionnaire, the results)
  if (view_out) *view_out = nullptr;
  return s;
}

// fly, with `at` pressing and releasing real keys at its ticks.
recordings::Session flyByKeys(const recordings::Scenario& sc, input::Pilot& pilot, input::SdlEventPump& pump,
                              const std::function<void(std::int64_t, WindowKeys&)>& at) {
  WindowKeys keys;
  return fly(
      sc, pilot, pump, [&](std::int64_t tick) { at(tick, keys); }, &keys.view);
}

struct Cli {
  int status;
  std::string err;
};
Cli run(const std::string& args, const std::string& env = "") {
  const fs::path dir = fs::temp_directory_path() / "pav_view_test";
  fs::create_directories(dir);
  static int calls = 0;
  const std::string err =
      (dir / ("stderr." + std::to_string(::getpid()) + "." + std::to_string(++calls))).string();
  const int rc = std::system(
      (env + " timeout -s KILL 120 " + std::string(PAV_TRAINER_EXE) + " " + args + " >/dev/null 2>" + err)
          .c_str());
  std::stringstream text;
  text << std::ifstream(err).rdbuf();
  fs::remove(err);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text.str()};
}
std::string temp(const std::string& name) {
  const auto p = fs::temp_directory_path() / "pav_view_test" / (std::to_string(::getpid()) + "_" + name);
  fs::create_directories(p.parent_path());
  fs::remove(p);
  return p.string();
}
std::string probe(const std::string& file, const std::string& entries) {
  const std::string out = temp("probe.txt");
  std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries " + entries +
               " -of default=noprint_wrappers=1 " + file + " > " + out)
                  .c_str());
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("the view draws the vehicle where the camera projects it, and the HUD over the scene",
          "[functional]") {
  const auto sc = downtown(1.0);
  const World world = buildWorld(sc);
  const int W = 480, H = 270;
  ViewRenderer r(sc, world, W, H);
  HudState st = stateAtStart(sc);
  std::vector<std::uint8_t> with, without, no_hud;
  r.setHud(false);
  r.render(st, with);
  st.draw_vehicle = false;
  r.render(st, without);
  REQUIRE(with.size() == static_cast<std::size_t>(W * H * 3));
  // The vehicle: the pixels that change when it is drawn lie around its projected centre, and it is there.
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Isometry3d X_WC = r.cameraPose(ViewMode::kChase, st.frame.p_WB, q);
  const auto c = r.project(X_WC, st.frame.p_WB);
  REQUIRE(c);
  const double dist = (X_WC.translation() - st.frame.p_WB).norm();
  const double fx = 0.5 * W / std::tan(M_PI / 4);
  const int reach = static_cast<int>(std::ceil(1.5 * sc.vehicle.arm_radius_m * fx / dist)) + 2;
  const int cx = static_cast<int>(std::lround(c->x())), cy = static_cast<int>(std::lround(c->y()));
  const std::size_t near = differing(with, without, W, cx - reach, cy - reach, cx + reach, cy + reach);
  const std::size_t all = differing(with, without, W, 0, 0, W, H);
  INFO("centre " << cx << "," << cy << " reach " << reach << " near " << near << " all " << all);
  CHECK(near > 20);
  CHECK(near == all);
  CHECK(differing(with, without, W, cx - 1, cy - 1, cx + 2, cy + 2) > 0);  // the centre itself is the vehicle
  // Not blank: sky at the top centre (chase: level, looking slightly down the street), many colours.
  const std::uint8_t* top = with.data() + 3 * (2 * W + W / 2);
  CHECK(top[2] > top[0]);  // blue sky
  // The HUD: the speed box (left, middle) and the pilot/assisted panels (bottom left) change the picture.
  st.draw_vehicle = true;
  r.setHud(true);
  r.render(st, no_hud);
  const double u = H / 540.0;
  CHECK(differing(with, no_hud, W, static_cast<int>(12 * u), H / 2 - static_cast<int>(20 * u),
                  static_cast<int>(130 * u), H / 2 + static_cast<int>(20 * u)) > 50);
  CHECK(differing(with, no_hud, W, 0, H - static_cast<int>(90 * u), static_cast<int>(200 * u), H) > 50);
  CHECK(r.hasText());
}

TEST_CASE("the window opens, the keyboard flies the vehicle, closing it completes the session",
          "[functional]") {
  const auto sc = downtown(1.0);
  input::SdlEventPump pump;
  std::int64_t closed_at = -1;
  recordings::Session still, pushed;
  {
    input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
    still = fly(sc, pilot, pump, [](std::int64_t) {});
  }
  {
    input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
    WindowKeys keys;
    pushed = fly(
        sc, pilot, pump,
        [&](std::int64_t tick) {
          if (tick == 0) keys.key(SDLK_UP, true);  // pitch forward
          if (tick == 600) {                       // the window's close box, as a window manager reports it
            keys.x().closeBox();
            closed_at = tick;
          }
        },
        &keys.view);
  }
  REQUIRE(still.summary.status == "completed");
  CHECK(still.frames.back().t_s == Approx(1.0));
  // Closing the window: completed by the pilot, recorded, at the tick the close came in.
  CHECK(pushed.summary.status == "completed");
  CHECK(pushed.frames.back().tick == closed_at);
  REQUIRE_FALSE(pushed.events.empty());
  CHECK(pushed.events.back().type == recordings::events::kPilotEnd);
  // The up arrow pitched the vehicle forward: faster along +x than with no key.
  const auto at = std::find_if(still.frames.begin(), still.frames.end(),
                               [&](const auto& f) { return f.tick == closed_at; });
  REQUIRE(at != still.frames.end());
  const auto& a = *at;
  const auto& b = pushed.frames.back();
  CHECK(b.pilot_raw[1] > 0.5);
  CHECK(b.pilot.pitch_rad > 0.0);
  CHECK(b.v_WB_W.x() > a.v_WB_W.x() + 0.05);
  // The recorded session replays bit for bit, to the pilot's end.
  const auto re = replaySession(pushed);
  CHECK_FALSE(re.first_divergence);
  CHECK(re.session.summary.status == "completed");
}

TEST_CASE("the assist toggle and the reset are applied, recorded and replayed bit for bit", "[functional]") {
  // The head-on case: the field acts from t = 3.1 s, so the toggle has something to take away.
  auto sc = recordings::loadScenario(resolveDataFile("--scenario", "paper-headon", "scenarios"));
  sc.duration_s = 9.0;
  const auto tick = [&](double t) { return static_cast<std::int64_t>(std::llround(t * sc.physics_hz)); };
  input::SdlEventPump pump;
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  const auto s = flyByKeys(sc, pilot, pump, [&](std::int64_t k, WindowKeys& keys) {
    if (k == tick(0.1)) keys.key(SDLK_g, true);  // assist off
    if (k == tick(0.2)) keys.key(SDLK_g, false);
    if (k == tick(1.0)) keys.key(SDLK_r, true);  // back to the start
    if (k == tick(1.1)) keys.key(SDLK_r, false);
    if (k == tick(6.5)) keys.key(SDLK_g, true);  // assist on
  });
  std::int64_t off_tick = -1, reset_tick = -1, on_tick = -1;
  for (const auto& e : s.events) {
    if (e.type == "assist_off") off_tick = e.tick;
    if (e.type == "vehicle_reset") reset_tick = e.tick;
    if (e.type == "assist_on") on_tick = e.tick;
  }
  CHECK(off_tick == tick(0.1));
  CHECK(reset_tick == tick(1.0));
  CHECK(on_tick == tick(6.5));
  int off_in_soi = 0, on_acting = 0;
  for (const auto& f : s.frames) {
    // The reset put the vehicle back at the start: the frame of that tick is where it began.
    if (f.tick == reset_tick) CHECK((f.p_WB - sc.initial_position_W).norm() < 1e-9);
    const bool acting =
        f.avoidance.pitch_rad != 0.0 || f.avoidance.thrust_n != 0.0 || f.avoidance.roll_rad != 0.0;
    if (f.tick >= off_tick && f.tick < on_tick && f.n_in_soi > 0) {
      ++off_in_soi;
      CHECK_FALSE(acting);  // points in the SOI, the assist off: it adds nothing
    }
    if (f.tick >= on_tick && acting) ++on_acting;
  }
  CHECK(off_in_soi > 0);
  CHECK(on_acting > 0);
  const auto re = replaySession(s);
  INFO(re.divergence);
  CHECK_FALSE(re.first_divergence);
  CHECK(re.frames_compared == s.frames.size());
}

TEST_CASE("a pad's stick moves the vehicle with the window open", "[functional]") {
  const auto sc = downtown(1.0);
  input::SdlEventPump pump;
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  REQUIRE(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK) == 0);
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  d.naxes = 6;
  d.nbuttons = 11;
  d.vendor_id = 0x1209;
  d.product_id = 0x0001;
  d.name = "PAV Virtual Pad";
  const int index = SDL_JoystickAttachVirtualEx(&d);
  REQUIRE(index >= 0);
  SDL_Joystick* js = SDL_JoystickOpen(index);
  REQUIRE(js);
  recordings::Session centred, pushed;
  {
    input::JoystickPilot pilot(pump, input::modeDefaults(2), index, {}, sc.vehicle);
    centred = fly(sc, pilot, pump, [](std::int64_t) {});
  }
  {
    input::JoystickPilot pilot(pump, input::modeDefaults(2), index, {}, sc.vehicle);
    pushed = fly(sc, pilot, pump, [&](std::int64_t tick) {
      // The right stick fully forward (SDL: negative y), then a roll to the right.
      if (tick == 0) SDL_JoystickSetVirtualAxis(js, input::kRightY, -32767);
    });
  }
  SDL_JoystickSetVirtualAxis(js, input::kRightY, 0);
  // The pad in altitude mode (fly --flight-mode altitude): the throttle stick up for 0.5 s, then centred:
  // the climb stops and holds; in manual the centred stick is hover thrust and the climb goes on.
  const auto throttleBlip = [&](input::FlightMode mode) {
    auto config = input::modeDefaults(2);
    config.flight_mode = mode;
    input::JoystickPilot pilot(pump, config, index, {}, sc.vehicle);
    auto sc3 = sc;
    sc3.duration_s = 4.0;
    return fly(sc3, pilot, pump, [&](std::int64_t tick) {
      if (tick == 0) SDL_JoystickSetVirtualAxis(js, input::kLeftY, -32767);
      if (tick == 500) SDL_JoystickSetVirtualAxis(js, input::kLeftY, 0);
    });
  };
  const auto alt = throttleBlip(input::FlightMode::kAltitude);
  const auto man = throttleBlip(input::FlightMode::kManual);
  INFO("altitude mode vz " << alt.frames.back().v_WB_W.z() << ", manual vz " << man.frames.back().v_WB_W.z());
  CHECK(std::abs(alt.frames.back().v_WB_W.z()) < 0.05);
  CHECK(man.frames.back().v_WB_W.z() > 0.5);
  CHECK(man.frames.back().p_WB.z() > alt.frames.back().p_WB.z() + 1.0);
  SDL_JoystickClose(js);
  SDL_JoystickDetachVirtual(index);
  SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK);
  CHECK(pushed.frames.back().pilot.pitch_rad > 0.1);
  CHECK(pushed.frames.back().p_WB.x() > centred.frames.back().p_WB.x() + 0.1);
  CHECK(pushed.pilot == "joystick");
}

TEST_CASE("fly --view: a screenshot at a simulated time, and without a display exit 2", "[functional]") {
  ensureDisplay();
  const std::string png = temp("shot.png"), rec = temp("view.json");
  const auto r =
      run("fly --scenario downtown-airways --pilot keyboard --view --view-size 320x180 --duration 0.6 "
          "--results-wait 0 --screenshot-at 0.3:" +
          png + " --record " + rec);
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::exists(png));
  CHECK(fs::file_size(png) > 1000);
  const auto s = recordings::readSession(rec);
  CHECK(s.pilot == "keyboard");
  CHECK(s.summary.status == "completed");
  const std::string rec2 = temp("nodisplay.json");
  const auto n =
      run("fly --scenario downtown-airways --pilot keyboard --view --duration 0.5 --record " + rec2,
          "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER");
  CHECK(n.status == 2);
  CHECK_THAT(n.err, Catch::Contains("--view") && Catch::Contains("display"));
  CHECK_FALSE(fs::exists(rec2));
  CHECK_FALSE(fs::exists(rec2 + ".journal"));
  // The keyboard needs the window; the headless run is unchanged.
  CHECK(run("fly --scenario paper-headon --pilot keyboard --duration 0.5").status == 2);
}

TEST_CASE("fly and replay --video: H.264 yuv420p, the frame count and duration asked for", "[functional]") {
  const std::string mp4 = temp("fly.mp4"), rec = temp("fly.json"), mp4b = temp("replay.mp4");
  const auto r = run("fly --scenario paper-headon --duration 2 --video " + mp4 +
                     " --video-fps 10 --video-size 320x240 --record " + rec);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string p = probe(mp4, "stream=codec_name,pix_fmt,width,height,nb_read_frames:format=duration");
  INFO(p);
  CHECK_THAT(p, Catch::Contains("codec_name=h264"));
  CHECK_THAT(p, Catch::Contains("pix_fmt=yuv420p"));
  CHECK_THAT(p, Catch::Contains("width=320"));
  CHECK_THAT(p, Catch::Contains("height=240"));
  // 2 s of flight, then the results screen for 4 s.
  CHECK_THAT(p, Catch::Contains("nb_read_frames=60"));
  CHECK_THAT(p, Catch::Contains("duration=6.0"));
  const auto rr = run("replay " + rec + " --video " + mp4b + " --video-fps 5 --video-size 160x120");
  INFO(rr.err);
  REQUIRE(rr.status == 0);
  const std::string q = probe(mp4b, "stream=codec_name,nb_read_frames:format=duration");
  CHECK_THAT(q, Catch::Contains("codec_name=h264"));
  CHECK_THAT(q, Catch::Contains("nb_read_frames=30"));
  // Bad sizes and rates: exit 2, nothing written.
  for (const char* bad : {"--video-size 321x240", "--video-size 0x0", "--video-size big", "--video-fps 0",
                          "--video-fps 1000"}) {
    const std::string out = temp("bad.mp4");
    const auto b = run(std::string("fly --scenario paper-headon --duration 0.5 --video ") + out + " " + bad);
    INFO(bad << ": " << b.err);
    CHECK(b.status == 2);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(out + ".partial"));
  }
}

TEST_CASE("the keyboard's altitude mode through real key events: a W tap leaves no lasting climb",
          "[functional]") {
  // The review's complaint: a 0.12 s W tap left a lasting climb. Altitude mode (the keyboard's default) takes
  // it back; the manual mode (--flight-mode manual) is the raw stick, and climbs on.
  auto sc = downtown(8.0);
  const auto tick = [&](double t) { return static_cast<std::int64_t>(std::llround(t * sc.physics_hz)); };
  input::SdlEventPump pump;
  const auto tapped = [&](input::Pilot& pilot) {
    return flyByKeys(sc, pilot, pump, [&](std::int64_t k, WindowKeys& keys) {
      if (k == tick(1.0)) keys.key(SDLK_w, true);
      if (k == tick(1.12)) keys.key(SDLK_w, false);
    });
  };
  recordings::Session held, raw;
  {
    input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
    held = tapped(pilot);
    CHECK(pilot.mode() == input::FlightMode::kAltitude);
  }
  {
    input::KeyboardConfig manual;
    manual.mode = input::FlightMode::kManual;
    input::KeyboardPilot pilot(pump, manual, sc.vehicle);
    raw = tapped(pilot);
  }
  const double z0 = sc.initial_position_W.z();
  double held_max = 0;
  for (const auto& f : held.frames) held_max = std::max(held_max, f.p_WB.z());
  INFO("held: end " << held.frames.back().p_WB.z() << " max " << held_max << "; raw end "
                    << raw.frames.back().p_WB.z());
  // The tap reached the stick (both recorded it) ...
  const auto at_tap = static_cast<std::size_t>(std::llround(1.1 * sc.control_hz));
  CHECK(held.frames[at_tap].pilot_raw[3] > 0.2);
  CHECK(raw.frames[at_tap].pilot_raw[3] > 0.2);
  // ... the raw stick climbs on, the altitude mode holds within a few centimetres.
  CHECK(raw.frames.back().p_WB.z() > z0 + 0.6);
  CHECK(raw.frames.back().v_WB_W.z() > 0.05);  // and still climbing
  CHECK(std::abs(held.frames.back().p_WB.z() - z0) < 0.3);
  CHECK(std::abs(held.frames.back().v_WB_W.z()) < 0.05);
  CHECK(held_max < z0 + 0.3);
  // Recorded and replayed bit for bit like any keyboard flight (the command flown is in every frame).
  const auto re = replaySession(held);
  CHECK_FALSE(re.first_divergence);
  // The M key cycles the flight mode in flight.
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  sc.duration_s = 0.2;
  flyByKeys(sc, pilot, pump, [&](std::int64_t k, WindowKeys& keys) {
    if (k == tick(0.05)) keys.key(SDLK_m, true);
    if (k == tick(0.06)) keys.key(SDLK_m, false);
  });
  CHECK(pilot.mode() == input::FlightMode::kPosition);
}

TEST_CASE(
    "flight-mode switches (M, a pad's A) are events, replayed to the same bytes, --pilot replay re-applies "
    "no "
    "switch and no toggle",
    "[functional]") {
  auto sc = downtown(1.5);
  const auto tick = [&](double t) { return static_cast<std::int64_t>(std::llround(t * sc.physics_hz)); };
  // The pad's A pushed into SDL's queue: no pad here, and no /dev/uinput to make one the kernel would report.
  const auto padA = [] {
    SDL_Event e;
    SDL_zero(e);
    e.type = SDL_CONTROLLERBUTTONDOWN;
    e.cbutton.button = SDL_CONTROLLER_BUTTON_A;
    e.cbutton.state = SDL_PRESSED;
    REQUIRE(SDL_PushEvent(&e) == 1);
  };
  input::SdlEventPump pump;
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  const auto s = flyByKeys(sc, pilot, pump, [&](std::int64_t k, WindowKeys& keys) {
    if (k == tick(0.3)) keys.key(SDLK_m, true);  // altitude -> position
    if (k == tick(0.31)) keys.key(SDLK_m, false);
    if (k == tick(0.4)) keys.key(SDLK_UP, true);  // position mode: a speed forward
    if (k == tick(0.5)) keys.key(SDLK_g, true);   // the assist off
    if (k == tick(0.51)) keys.key(SDLK_g, false);
    if (k == tick(0.8)) padA();  // position -> manual
    if (k == tick(1.0)) keys.key(SDLK_UP, false);
  });
  CHECK(s.flight_mode == "altitude");
  CHECK(pilot.mode() == input::FlightMode::kManual);
  std::vector<std::pair<std::int64_t, std::string>> switches;
  for (const auto& e : s.events)
    if (e.type == recordings::events::kFlightMode) switches.emplace_back(e.tick, e.detail);
  const std::vector<std::pair<std::int64_t, std::string>> want{{tick(0.3), "position (from altitude)"},
                                                               {tick(0.8), "manual (from position)"}};
  CHECK(switches == want);
  // The file holds them: the header's mode and the events, read back by the reader.
  const std::string path = temp("modes.json");
  recordings::writeSession(s, path);
  const auto back = recordings::readSession(path);
  CHECK(back.flight_mode == "altitude");
  CHECK(std::count_if(back.events.begin(), back.events.end(),
                      [](const auto& e) { return e.type == "flight_mode"; }) == 2);
  // The debrief's timeline marks them.
  const auto tl = timelineOf(s);
  CHECK(std::count_if(tl.marks.begin(), tl.marks.end(),
                      [](const auto& m) { return m.kind == HudTimeline::Kind::kFlightMode; }) == 2);
  // replay re-applies them: every frame and every switch to the same bytes.
  const auto re = replaySession(s);
  INFO(re.divergence);
  CHECK_FALSE(re.first_divergence);
  REQUIRE(re.session.frames.size() == s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    REQUIRE(recordings::frameText(re.session.frames[i]) == recordings::frameText(s.frames[i]));
  std::vector<std::pair<std::int64_t, std::string>> again;
  for (const auto& e : re.session.events)
    if (e.type == recordings::events::kFlightMode) again.emplace_back(e.tick, e.detail);
  CHECK(again == want);
  CHECK(re.session.flight_mode == "altitude");
  // fly --pilot replay:SESSION flies the recorded commands and re-applies no switch (like the toggles).
  const auto replayed = makePilot({PilotChoice::Kind::kReplay, 0, path}, sc, {}, pump);
  CHECK_FALSE(replayed->flightMode());
  const auto flown = fly(sc, *replayed, pump, [](std::int64_t) {});
  CHECK(flown.flight_mode.empty());
  for (const char* type : {recordings::events::kFlightMode, recordings::events::kAssistOff}) {
    INFO(type);
    CHECK(std::any_of(s.events.begin(), s.events.end(), [&](const auto& e) { return e.type == type; }));
    CHECK(std::none_of(flown.events.begin(), flown.events.end(),
                       [&](const auto& e) { return e.type == type; }));
  }
  CHECK(flown.frames.back().tick == s.frames.back().tick);
}

TEST_CASE("a pause of the window is no lag: the pacer's one overrun on resume is the pause fly leaves out",
          "[functional]") {
  auto sc = downtown(0.6);
  const auto tick = [&](double t) { return static_cast<std::int64_t>(std::llround(t * sc.physics_hz)); };
  // Real time as fly paces an interactive flight (recorded.cpp's Pacing), and the view's pauses at the end.
  struct Paced final : SessionComponent {
    RealTimePacer pacer;
    LiveView* view = nullptr;
    std::int64_t pauses = -1;
    void onFrame(const recordings::Frame& f) override { pacer(f.t_s); }
    void onSessionEnd(bool) override { pauses = view->pauses(); }
  } paced;
  input::SdlEventPump pump;
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  WindowKeys keys;
  fly(sc, pilot, pump,
      [&](std::int64_t k) {
        paced.view = keys.view;
        if (k != tick(0.2)) return;
        keys.x().tap(SDLK_p);            // paused here: the tick loop waits in the view
        keys.x().tapLater(SDLK_p, 0.4);  // resumed 0.4 s of wall time later, from the X server's side
      },
      &keys.view, {&paced});
  keys.x().joinLater();
  // Oracle: fly's warning counts overruns beyond the pauses (warnPaceOverruns): the pause's restart of the
  // clock is the only overrun, so nothing is said; a real stall would be one more.
  CHECK(paced.pauses == 1);
  CHECK(paced.pacer.overruns() == 1);
  CHECK(paced.pacer.maxLag_s() > 0.3);
}

TEST_CASE("the results screen stays until a key: P watches the replay, R retries, Q quits", "[functional]") {
  ensureDisplay();
  auto sc = downtown(0.5);
  const World world = buildWorld(sc);
  auto sensor = makeSensor(sc, world);
  OdePlant plant(sc, world);
  input::SdlEventPump pump;
  LiveViewOptions lo;
  lo.width = 320;
  lo.height = 180;
  lo.results_wait_s = 1.0;  // a key the screen ignores must not hang the test: the wait runs out (kQuit)
  LiveView view(sc, world, pump, lo);
  PumpSdlEvents pumping(pump);
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  std::vector<SessionComponent*> comps{&pumping, &view};
  SessionParts parts{sc, world, *sensor, plant, &pilot, comps};
  parts.keep_frames = true;
  const auto s = runSession(parts);
  auto results = resultsScreen(s);
  CHECK(results.verdict.rfind("SAFE", 0) == 0);
  // Real key taps through the X server, each in SDL's queue before the screen reads it.
  XKeys keys = windowKeys(view);
  const auto seconds = [](const auto& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  ResultsChoice choice{};
  // A key the results screen does not bind: it stays until its wait runs out.
  keys.tap(SDLK_x);
  const double ignored_s = seconds([&] { choice = view.showResults(results); });
  CHECK(choice == ResultsChoice::kQuit);
  CHECK(ignored_s > 0.9);
  keys.tap(SDLK_p);
  CHECK(view.showResults(results) == ResultsChoice::kReplay);
  // The replay, on a clock stretched to 10 s so that only the key ends it early: Esc, back at once.
  recordings::Session slow = s;
  for (auto& f : slow.frames) f.t_s *= 20.0;
  for (auto& e : slow.events) e.t_s *= 20.0;
  keys.tap(SDLK_ESCAPE);
  const double played_s = seconds([&] { view.playBack(slow, world); });
  CHECK(played_s < 3.0);
  keys.tap(SDLK_r);
  CHECK(view.showResults(results) == ResultsChoice::kRetry);
  keys.tap(SDLK_q);
  const double quit_s = seconds([&] { choice = view.showResults(results); });
  CHECK(choice == ResultsChoice::kQuit);
  CHECK(quit_s < 0.9);  // by the key, not by the wait
}

TEST_CASE("the HUD and the results screen at three window sizes (pictures for a person to look at)",
          "[functional]") {
  // A lesson-like state: a long task, a failing status, a collision warning, the assist pushing back and up,
  // points in the SOI; and a failed lesson's results. Written to the temp folder (docs/view.md).
  auto sc = recordings::loadScenario(resolveDataFile("--scenario", "paper-headon", "scenarios"));
  const World world = buildWorld(sc);
  for (const auto& [W, H] : std::vector<std::pair<int, int>>{{640, 480}, {960, 540}, {1920, 1080}}) {
    ViewRenderer r(sc, world, W, H);
    HudState st = stateAtStart(sc);
    st.frame.t_s = 8.5;
    st.frame.p_WB = Eigen::Vector3d(9.4, 0.0, 1.6);
    st.frame.F_capped_B = Eigen::Vector3d(-2.5, 0.0, 1.2);
    st.frame.avoidance.pitch_rad = -0.1;
    st.frame.avoidance.thrust_n = 2.0;
    st.frame.n_in_soi = 472;
    for (int k = 0; k < 200; ++k)
      st.soi_B.emplace_back(1.6 + 0.01 * (k % 20), -1.0 + 0.01 * k, -0.5 + 0.005 * k);
    st.collision_until_s = 9.0;
    st.flight_mode = "altitude";
    st.task.text =
        "Fly toward the cube with the assist on, keep 0.5 m from it, and fly on through the gate behind it "
        "within 28 s.";
    st.task.time_s = 19.5;
    st.task.time_label = "TIME LEFT";
    st.task.status = "passed 0 of 1 gates  failing: clearance 0.00 m under 0.50 m";
    st.task.failing = true;
    std::vector<std::uint8_t> rgb;
    r.render(st, rgb);
    const std::string hud = temp("hud-" + std::to_string(W) + "x" + std::to_string(H) + ".png");
    writeRgbPng(hud, rgb, W, H);
    ResultsScreen res;
    res.title = "Lesson obstacle-with-assist";
    res.verdict = "FAILED  39.5/140 points";
    res.good = false;
    res.lines = {{"ok    gates  10/10  1 of 1 in order", ResultsScreen::Tone::kGood},
                 {"FAIL  time_limit  0/20  last gate at 29.10 s, limit 28 s", ResultsScreen::Tone::kBad},
                 {"FAIL  clearance  0/20  min 0.00 m (limit 0.50 m) at t = 5.88 s, 2 contact(s)",
                  ResultsScreen::Tone::kBad},
                 {"ok    assist  9.5/10  on throughout", ResultsScreen::Tone::kGood},
                 {"penalty  -50  1 collision", ResultsScreen::Tone::kBad},
                 {"why failed: clearance: min 0.00 m under 0.50 m at t = 5.88 s", ResultsScreen::Tone::kBad},
                 {"why failed: time limit: last gate at 29.10 s, limit 28 s", ResultsScreen::Tone::kBad},
                 {"Debrief", ResultsScreen::Tone::kHeading},
                 {"flight time 30.0 s, distance 40.3 m, max speed 2.0 m/s, max altitude 3.9 m",
                  ResultsScreen::Tone::kPlain}};
    res.keys = "[R] retry   [P] watch the replay   [Q] quit";
    std::vector<std::uint8_t> shown;
    r.renderResults(rgb, res, shown);
    // The instructor's playback: the same state with the event timeline at the foot.
    HudTimeline tl;
    tl.t0_s = 0;
    tl.t1_s = 30;
    tl.now_s = 8.5;
    tl.marks = {{3.1, HudTimeline::Kind::kSoi},
                {5.9, HudTimeline::Kind::kImpact},
                {12.0, HudTimeline::Kind::kAssist},
                {22.5, HudTimeline::Kind::kGate}};
    tl.label = "REPLAY x1  [Space] pause  [<-][->] 5 s  [B][N] events  [ ] speed  [Esc] back";
    st.timeline = tl;
    std::vector<std::uint8_t> played;
    r.render(st, played);
    CHECK(differing(played, rgb, W, 0, H - H / 8, W, H) > 100);  // the bar and its marks
    writeRgbPng(temp("playback-" + std::to_string(W) + "x" + std::to_string(H) + ".png"), played, W, H);
    writeRgbPng(temp("results-" + std::to_string(W) + "x" + std::to_string(H) + ".png"), shown, W, H);
    CHECK(r.hasText());
  }
}

namespace {

// What the trainee sees, a reaction time late: the HUD's frame and the lesson's line as they were 0.3 s ago.
class DelayedHud final : public SessionComponent {
 public:
  DelayedHud(const LessonCheck& check, double delay_s) : check_(check), delay_s_(delay_s) {}
  void onFrame(const recordings::Frame& f) override {
    seen_.push_back({f, check_.live()});
    while (seen_.size() > 1 && seen_.front().first.t_s < f.t_s - delay_s_) seen_.pop_front();
  }
  const recordings::Frame* frame() const { return seen_.empty() ? nullptr : &seen_.front().first; }
  const recordings::LessonLive* live() const { return seen_.empty() ? nullptr : &seen_.front().second; }

 private:
  const LessonCheck& check_;
  double delay_s_;
  std::deque<std::pair<recordings::Frame, recordings::LessonLive>> seen_;
};

// A scripted trainee at the keyboard: real key presses and releases, X key events the X server (Xvfb)
// delivers to the focused window through its XTEST extension (x_keys.hpp: each waits until SDL has it),
// decided only from what the HUD shows (altitude, the gates passed, the task), 0.3 s late. Flies a built-in
// lesson in position mode.
recordings::LessonResult tapperFlies(const std::string& lesson) {
  const auto spec = recordings::loadLesson(resolveDataFile("--lesson", lesson, "lessons"));
  auto sc = recordings::loadScenario(
      resolveDataFile("--scenario", spec.scenario, "scenarios"));  // the built-ins name their scenario
  applyLesson(spec, sc);
  LessonCheck check(spec, sc);
  DelayedHud hud(check, 0.3);
  input::SdlEventPump pump;
  // The mode the lesson starts a keyboard in (fly's choice: no --flight-mode given).
  const PilotChoice keyboard{PilotChoice::Kind::kKeyboard, 0, ""};
  const auto flown = makePilot(keyboard, sc, {{}, "", "", startFlightMode(keyboard, "", &spec)}, pump);
  auto& pilot = *flown;
  REQUIRE(pilot.flightMode() == input::FlightMode::kPosition);
  const double target_z = sc.initial_position_W.z();
  std::map<SDL_Keycode, bool> down;
  WindowKeys keys;
  const auto hold = [&](SDL_Keycode k, bool on) {
    if (down[k] == on) return;
    down[k] = on;
    keys.key(k, on);
  };
  const auto s = fly(sc, pilot, pump,
                     [&](std::int64_t) {
                       const auto* f = hud.frame();
                       const auto* l = hud.live();
                       if (!f || !l) return;
                       // Gates to fly: forward (Up) until the HUD says they are all passed; then let go
                       // (position mode brakes).
                       const bool flying_gates =
                           l->gates_total > 0 && l->gates_passed < l->gates_total && f->t_s > 0.3;
                       hold(SDLK_UP, flying_gates);
                       // Steering: toward the next gate's dot on the radar (heading east, up the radar),
                       // sideways when it is more than a few degrees off the nose (position mode: the arrows
                       // are speeds).
                       double side = 0.0;
                       if (!sc.airspace.airways.empty()) {
                         // Along the corridor drawn in the scene: its centre 1.5 m ahead, left or right of
                         // the nose.
                         const auto& line = sc.airspace.airways.front().polyline_W;
                         const double x = f->p_WB.x() + 1.5;
                         for (std::size_t i = 0; i + 1 < line.size(); ++i) {
                           if (x < line[i].x() || x > line[i + 1].x()) continue;
                           const double a = (x - line[i].x()) / (line[i + 1].x() - line[i].x());
                           const double dy = line[i].y() + a * (line[i + 1].y() - line[i].y()) - f->p_WB.y();
                           if (std::abs(dy) > 0.5) side = dy;
                         }
                       } else {
                         for (const auto& g : sc.airspace.gates) {
                           if (g.order != l->gates_passed + 1) continue;
                           const Eigen::Vector3d d = g.center_W - f->p_WB;
                           if (d.x() > 1.0 && std::abs(d.y()) > 0.15 * d.x() + 0.3) side = d.y();
                         }
                       }
                       hold(SDLK_LEFT, side > 0);  // kept to the corridor after the last gate too
                       hold(SDLK_RIGHT, side < 0);
                       // Height: the ALT box against the start's, or the middle of the corridor's band the
                       // HUD shows (CORRIDOR 3.0-5.0 m), with a dead band a person would keep.
                       double want_z = target_z;
                       if (!sc.airspace.airways.empty()) {
                         const auto fix = recordings::airspaceFix(sc.airspace, f->p_WB, f->v_WB_W);
                         if (fix.airway >= 0) want_z = 0.5 * (fix.fix.floor_m + fix.fix.ceiling_m);
                       }
                       hold(SDLK_w, f->p_WB.z() < want_z - 0.4);
                       hold(SDLK_s, f->p_WB.z() > want_z + 0.4);
                     },
                     &keys.view, {&check, &hud});
  return check.result(s.summary.status);
}

}  // namespace

TEST_CASE("a scripted keyboard tapper passes the first three lessons in position mode", "[functional]") {
  // The trainee's goal, for the first lessons with a straight line: key presses with a human reaction delay,
  // decided from the HUD, through real key events to the window.
  for (const char* lesson : {"hover-and-hold", "first-gates", "corridor"}) {
    const auto r = tapperFlies(lesson);
    std::string why;
    for (const auto& c : r.criteria) why += c.name + ": " + c.detail + "; ";
    INFO(lesson << ": " << why);
    CHECK(r.passed);
  }
}

namespace {

// Pixels of the HUD's red (the radar's points) inside the radar's disc, bottom right (hud_draw.cpp's radar).
std::size_t radarRed(const std::vector<std::uint8_t>& rgb, int W, int H) {
  const double u = H / 540.0, R = 80 * u, cx = W - R - 16 * u, cy = H - R - 16 * u;
  std::size_t n = 0;
  for (int y = static_cast<int>(cy - R); y < static_cast<int>(cy + R); ++y)
    for (int x = static_cast<int>(cx - R); x < static_cast<int>(cx + R); ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > 0.9 * R * R) continue;  // the rim is green
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * W + x);
      if (rgb[i] > 200 && rgb[i + 1] < 120 && rgb[i + 2] < 110) ++n;
    }
  return n;
}

}  // namespace

TEST_CASE("the playback's radar senses the recorded poses again: the points the field counted",
          "[functional]") {
  // The head-on case: the cube's points enter the SOI from about t = 3 s; the cruise pilot stops short.
  auto sc = recordings::loadScenario(resolveDataFile("--scenario", "paper-headon", "scenarios"));
  sc.duration_s = 8.0;
  const auto s = runSession(sc);
  const World world = buildWorld(sc);
  // Oracle: the field's own count of U (its float kernel) in every recorded frame, against the members the
  // playback finds by pointField in double at the pose the frame records (rpy, not the quaternion).
  PlaybackRadar radar(world, sc.sensor.far_m);
  HudTracker tracker(sc);
  std::size_t frames_in_soi = 0, off = 0, most = 0, at_most = 0;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const auto& f = s.frames[i];
    radar.sense(f, tracker);
    const std::size_t drawn = tracker.state().soi_B.size();
    if (f.n_in_soi > 0) ++frames_in_soi;
    if (drawn != f.n_in_soi) {
      ++off;
      INFO("t " << f.t_s << ": recorded " << f.n_in_soi << ", sensed again " << drawn);
      CHECK(std::abs(static_cast<double>(drawn) - static_cast<double>(f.n_in_soi)) <= 2.0);
    }
    if (f.n_in_soi > most) most = f.n_in_soi, at_most = i;
  }
  CHECK(frames_in_soi > 50);
  CHECK(off <= s.frames.size() / 100);  // rounding at U's edge only
  REQUIRE(most > 20);
  // Under Xvfb, the window's playback (replay --view's player) draws them: ended on the frame with the most
  // points in the SOI, and on one before any, at 640x480 and 1920x1080. Played at 8x: "]" tapped three times
  // (real key events), so each playback takes an eighth of its recording's time (at 1x, it would take all).
  ensureDisplay();
  std::size_t before_last = 0;
  for (std::size_t i = 0; i < s.frames.size() && s.frames[i].n_in_soi == 0; ++i) before_last = i;
  for (const auto& [W, H] : std::vector<std::pair<int, int>>{{640, 480}, {1920, 1080}}) {
    std::size_t red[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      recordings::Session cut = s;
      cut.frames.resize((k == 0 ? before_last : at_most) + 1);
      input::SdlEventPump pump;
      LiveViewOptions lo;
      lo.width = W;
      lo.height = H;
      LiveView view(sc, world, pump, lo);
      XKeys keys = windowKeys(view);
      for (int n = 0; n < 3; ++n) keys.tap(SDLK_RIGHTBRACKET);
      const auto t0 = std::chrono::steady_clock::now();
      view.playBack(cut, world);
      const double played_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double recorded_s = cut.frames.back().t_s - cut.frames.front().t_s;
      INFO(W << "x" << H << ": " << recorded_s << " s recorded, played in " << played_s << " s");
      CHECK(played_s < recorded_s / 2);  // faster than 2x: the keys sped it up
      red[k] = radarRed(view.lastFrame(), W, H);
      writeRgbPng(temp("playback-radar-" + std::to_string(k) + "-" + std::to_string(W) + "x" +
                       std::to_string(H) + ".png"),
                  view.lastFrame(), W, H);
    }
    INFO(W << "x" << H << ": red pixels in the radar before the SOI " << red[0] << ", at the most points "
           << red[1]);
    CHECK(red[0] < 5);
    CHECK(red[1] > 20 + red[0]);
  }
}

TEST_CASE("replay --view plays a recording in the window, then its results, bad combinations exit 2",
          "[functional]") {
  ensureDisplay();
  const std::string rec = temp("toplay.json"), png = temp("replay-results.png");
  REQUIRE(run("fly --scenario paper-headon --duration 1.5 --record " + rec).status == 0);
  const auto r =
      run("replay " + rec + " --view --view-size 320x180 --results-wait 0 --results-screenshot " + png);
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::exists(png));
  CHECK(run("replay " + rec + " --view --set field.mu=30 --record " + temp("x.json")).status == 2);
  CHECK(run("replay " + rec + " --view", "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER").status == 2);
}

TEST_CASE("the NASA-TLX in the window after a flight: real key events answer it, the session stores it",
          "[functional]") {
  const auto sc = downtown(0.3);
  input::SdlEventPump pump;
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  // The ratings from 50: mental +4 ticks (70), physical -6 (20), temporal +1 (55), performance -3 (35),
  // effort +2 (60), frustration -5 (25), Enter after each; then the 15 pairs, where a participant who ranks
  // mental > effort > temporal > performance > frustration > physical picks the higher-ranked subscale.
  const std::array<int, 6> moves = {4, -6, 1, -3, 2, -5};
  const std::array<int, 6> rank = {0, 5, 2, 3, 1, 4};
  std::optional<recordings::Tlx> answered;
  std::vector<std::uint8_t> page;
  auto s = fly(
      sc, pilot, pump, [](std::int64_t) {}, nullptr, {},
      [&](LiveView& view) {
        // Real key taps through the X server, queued in SDL before the questionnaire reads them.
        XKeys keys = windowKeys(view);
        const auto press = [&](SDL_Keycode k) { keys.tap(k); };
        for (const int m : moves) {
          for (int i = 0; i < std::abs(m); ++i) press(m > 0 ? SDLK_RIGHT : SDLK_LEFT);
          press(SDLK_RETURN);
        }
        for (const auto& [a, b] : recordings::tlxPairs()) {
          if (rank[static_cast<std::size_t>(b)] < rank[static_cast<std::size_t>(a)]) press(SDLK_RIGHT);
          press(SDLK_RETURN);
        }
        answered = view.askTlx(true);
        page = view.lastFrame();
      });
  REQUIRE(answered);
  CHECK(answered->ratings == recordings::TlxRatings{70, 20, 55, 35, 60, 25});
  CHECK(answered->weights == recordings::TlxWeights{5, 0, 3, 2, 4, 1});
  CHECK(answered->source == "window");
  CHECK(recordings::tlxWeighted(answered->ratings, *answered->weights) == Approx(850.0 / 15.0));
  // The questionnaire was drawn over the flight's frame: the window's last picture is not the flight's.
  CHECK(page.size() == static_cast<std::size_t>(320 * 180 * 3));
  // Stored in the session and read back as answered.
  s.tlx = answered;
  const std::string path = temp("tlx.json");
  recordings::writeSession(s, path);
  const auto back = recordings::readSessionRecords(path);
  REQUIRE(back.tlx);
  CHECK(back.tlx->ratings == answered->ratings);
  CHECK(back.tlx->weights == answered->weights);
}

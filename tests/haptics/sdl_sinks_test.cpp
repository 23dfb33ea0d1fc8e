// The SDL sinks against SDL 2.26's virtual joystick: the rumble motors during a scripted approach, SDL's
// repeat suppression and 2 s resend, the refresh duration as a stall guard, (0, 0) at the end and on unplug;
// the force-feedback mappings (no SDL_Haptic device exists in the test machine: /dev/uinput is absent).
#include "haptics/sdl_sinks.hpp"

#include <SDL.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/recorded_cue.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/haptic_cue.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

using namespace pav;

struct Call {
  std::int64_t tick;
  Uint16 low, high;
};

struct VirtualPad {
  std::vector<Call> calls;
  std::int64_t tick = -1;  // the session's current tick (set by TickMark)
  int index = -1;

  static int SDLCALL onRumble(void* self, Uint16 low, Uint16 high) {
    auto* p = static_cast<VirtualPad*>(self);
    p->calls.push_back({p->tick, low, high});
    return 0;
  }
  void attach() {
    SDL_VirtualJoystickDesc d{};
    d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    d.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    d.naxes = SDL_CONTROLLER_AXIS_MAX;
    d.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
    d.axis_mask = (1u << SDL_CONTROLLER_AXIS_MAX) - 1;
    d.button_mask = (1u << SDL_CONTROLLER_BUTTON_MAX) - 1;
    d.name = "pav virtual pad";
    d.userdata = this;
    d.Rumble = &VirtualPad::onRumble;
    index = SDL_JoystickAttachVirtualEx(&d);
    REQUIRE(index >= 0);
  }
};

// A virtual pad attached from its construction, before the event pump that is to see it.
struct AttachedPad : VirtualPad {
  AttachedPad() { attach(); }
};

// One reference on SDL's joystick subsystem for the test's lifetime (virtual devices need it).
struct SdlScope {
  SdlScope() {
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    REQUIRE(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS) == 0);
  }
  ~SdlScope() { SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS); }
};

struct TickMark final : trainer::SessionComponent {
  explicit TickMark(VirtualPad& p) : pad(p) {}
  void beforeControl(const trainer::TickContext& ctx) override { pad.tick = ctx.tick; }
  VirtualPad& pad;
};

haptics::Cue cueOf(double intensity, haptics::Law law = haptics::Law::kForce) {
  haptics::Cue c;
  c.law = law;
  c.intensity = intensity;
  c.active = intensity > 0;
  return c;
}

void pumpFor(input::SdlEventPump& pump, double seconds, const std::function<void()>& each = {}) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (each) each();
    pump.pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace

TEST_CASE("rumble levels: intensity on the low motor, its square (force) or itself (vibration) on the high",
          "[unit]") {
  CHECK(haptics::rumbleLevels(cueOf(0.0)) == std::pair<std::uint16_t, std::uint16_t>{0, 0});
  CHECK(haptics::rumbleLevels(cueOf(1.0)) == std::pair<std::uint16_t, std::uint16_t>{65535, 65535});
  CHECK(haptics::rumbleLevels(cueOf(0.5)) == std::pair<std::uint16_t, std::uint16_t>{32768, 16384});
  CHECK(haptics::rumbleLevels(cueOf(0.5, haptics::Law::kVibration)) ==
        std::pair<std::uint16_t, std::uint16_t>{32768, 32768});
  CHECK(haptics::rumbleLevels(cueOf(std::nan(""))) == std::pair<std::uint16_t, std::uint16_t>{0, 0});
}

TEST_CASE("rumble: a virtual pad feels the approach rise, nothing outside the SOI, and (0, 0) at the end",
          "[functional]") {
  SdlScope sdl;
  AttachedPad pad;
  input::SdlEventPump pump;
  {
    haptics::RumbleSink sink(pump, pad.index);
    REQUIRE(sink.attached());
    auto sc = recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
    sc.duration_s = 7.0;
    sc.haptics.law = haptics::Law::kForce;
    const trainer::World world = trainer::buildWorld(sc);
    const auto sensor = trainer::makeSensor(sc, world);
    input::CruisePilot pilot(sc.pilot, sc.vehicle);
    TickMark mark(pad);
    trainer::PumpSdlEvents pumping(pump);
    trainer::HapticsCue cue(sc.haptics, sc.control_hz, &pilot, {&sink});
    std::vector<trainer::SessionComponent*> parts{&mark, &pumping, &cue};
    const auto s = trainer::runSession(sc, world, pilot, *sensor, parts);
    cue.end(false);
    pump.pump();

    double t_enter = -1;
    for (const auto& e : s.events)
      if (e.type == recordings::events::kSoiEnter && t_enter < 0) t_enter = e.t_s;
    REQUIRE(t_enter > 0);
    REQUIRE(pad.calls.size() > 20);
    // Every value the pad got is the recorded cue of that tick's frame (SDL passes on changes only).
    std::size_t rising = 0;
    Uint16 prev = 0;
    for (std::size_t i = 0; i + 1 < pad.calls.size(); ++i) {
      const Call& c = pad.calls[i];
      INFO("call " << i << " at tick " << c.tick);
      REQUIRE(c.tick >= 0);
      const auto& f = s.frames[static_cast<std::size_t>(c.tick / 5)];
      const auto want = haptics::rumbleLevels(*recordings::recordedCue(f));
      REQUIRE(c.low == want.first);
      REQUIRE(c.high == want.second);
      if (f.t_s < t_enter) REQUIRE(c.low == 0);  // outside the SOI the motors stay off
      if (c.low > prev) ++rising;
      prev = c.low;
    }
    CHECK(rising > 20);                // intensities rise as the cube nears
    CHECK(pad.calls.back().low == 0);  // the session's end: both motors off
    CHECK(pad.calls.back().high == 0);
    CHECK(sink.requests().back() == std::pair<std::uint16_t, std::uint16_t>{0, 0});
  }
  SDL_JoystickDetachVirtual(pad.index);
}

TEST_CASE("rumble: SDL drops repeated values, re-sends every 2 s, and stops the motors when the ticks stop",
          "[functional]") {
  SdlScope sdl;
  AttachedPad pad;
  input::SdlEventPump pump;
  haptics::RumbleSink sink(pump, pad.index, {200});
  const haptics::Cue steady = cueOf(0.5);
  // 2.3 s of ticks at 200 Hz with the same cue: one call at the start, SDL's resend after 2 s, nothing else.
  pumpFor(pump, 2.3, [&] { sink.send(steady, 0.0); });
  REQUIRE(pad.calls.size() == 2);
  CHECK(pad.calls[0].low == 32768);
  CHECK(pad.calls[1].low == 32768);     // the resend
  CHECK(sink.requests().size() > 300);  // the sink asked every tick
  // A stall: no more ticks. Within the 200 ms refresh duration SDL turns the motors off by itself.
  pumpFor(pump, 0.35);
  REQUIRE(pad.calls.size() == 3);
  CHECK(pad.calls[2].low == 0);
  CHECK(pad.calls[2].high == 0);
}

TEST_CASE("rumble: unplugging sends (0, 0) and stops driving, and the same pad back resumes",
          "[functional]") {
  SdlScope sdl;
  AttachedPad pad;
  input::SdlEventPump pump;
  haptics::RumbleSink sink(pump, pad.index);
  sink.send(cueOf(0.8), 0.0);
  pump.pump();
  REQUIRE(pad.calls.size() == 1);
  REQUIRE(SDL_JoystickDetachVirtual(pad.index) == 0);
  pumpFor(pump, 0.05);
  CHECK_FALSE(sink.attached());
  CHECK(sink.requests().back() == std::pair<std::uint16_t, std::uint16_t>{0, 0});
  const auto n = sink.requests().size();
  sink.send(cueOf(0.8), 0.0);  // nothing to drive while it is gone
  CHECK(sink.requests().size() == n);
  pad.attach();  // the same pad (same GUID) back
  pumpFor(pump, 0.05);
  CHECK(sink.attached());
  sink.send(cueOf(0.3), 0.0);
  pump.pump();
  CHECK(pad.calls.back().low == haptics::rumbleLevels(cueOf(0.3)).first);
  sink.end(0.0, true);
  CHECK(pad.calls.back().low == 0);
  SDL_JoystickDetachVirtual(pad.index);
}

TEST_CASE("rumble: no such device is refused naming the option", "[functional]") {
  SdlScope sdl;
  input::SdlEventPump pump;
  CHECK_THROWS_WITH(haptics::RumbleSink(pump, 7), Catch::Contains("--haptics-rumble = 7: no such device"));
  CHECK_THROWS_WITH(haptics::ForceFeedbackSink(pump, 3),
                    Catch::Contains("--haptics-ff = 3: no such haptic device"));
}

TEST_CASE(
    "force feedback: SDL directions are where the force comes from, and springs resist the obstacle's side",
    "[unit]") {
  haptics::Cue c;
  c.law = haptics::Law::kForce;
  c.axes = {0.6, -0.8, 0.0};  // push right and back
  const auto e = haptics::constantEffect(c);
  CHECK(e.dir_x == -6000);  // a push to the right comes from the left
  CHECK(e.dir_y == -8000);  // a push back (toward the pilot, SDL's +y) comes from the front (-y)
  CHECK(e.level == 32767);  // |(0.6, -0.8)| = 1
  c.axes = {0.0, 0.25, 0.0};
  CHECK(haptics::constantEffect(c).level == 8192);
  c.law = haptics::Law::kStiffness;
  c.stiffness = {0.5, 0.25, 0.0};  // obstacle to the right and ahead
  const auto k = haptics::springCoefficients(c);
  CHECK(k.right_x == 16384);
  CHECK(k.left_x == 0);
  CHECK(k.left_y == 8192);  // forward is SDL's -y: its "left" coefficient
  CHECK(k.right_y == 0);
}

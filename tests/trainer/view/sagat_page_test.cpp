// The SAGAT probe's page (trainer/view/sagat_page.hpp): its keys as a state machine; and in the window,
// during a flight on a virtual X display, answered by real X key events over a blank screen (x_keys.hpp).
#include "trainer/view/sagat_page.hpp"

#include <SDL.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "input/keyboard_pilot.hpp"
#include "input/sdl_events.hpp"
#include "recordings/json/scenario_file.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/pacer.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/view_renderer.hpp"
#include "trainer/world/world.hpp"
#include "x_keys.hpp"

using namespace pav;
using namespace pav::trainer;
using recordings::SagatAnswer;
using recordings::SagatQuery;
using Kind = recordings::SagatAnswer::Kind;
namespace fs = std::filesystem;

namespace {

// The ladder as the brief for the window gives it (docs/view.md), written out: the oracle for the steps.
const std::vector<double> kLadder = {1,  1.5, 2,  3,   4,   5,   7,   10,  15,  20,  30,
                                     40, 50,  70, 100, 150, 200, 300, 400, 500, 700, 1000};

SagatAsk askOf(std::vector<SagatQuery> queries, int index = 0, int count = 1) {
  SagatAsk a;
  a.index = index;
  a.count = count;
  a.t_s = 12.25;
  a.queries = std::move(queries);
  a.truth.resize(a.queries.size());
  return a;
}

void press(SagatPage& p, AnswerKey k, int times = 1) {
  for (int i = 0; i < times; ++i) p.press(k);
}

SagatAnswer value(double d_m, double bearing_deg = 0.0) {
  SagatAnswer a;
  a.kind = Kind::kValue;
  a.distance_m = d_m;
  a.bearing_deg = bearing_deg;
  return a;
}
SagatAnswer kindOnly(Kind k) {
  SagatAnswer a;
  a.kind = k;
  return a;
}

void checkAnswers(const std::vector<SagatAnswer>& got, const std::vector<SagatAnswer>& want) {
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("query " << i);
    CHECK(static_cast<int>(got[i].kind) == static_cast<int>(want[i].kind));
    CHECK(got[i].distance_m == want[i].distance_m);
    CHECK(got[i].bearing_deg == want[i].bearing_deg);
  }
}

const std::vector<SagatQuery> kAll = {SagatQuery::kObstacle, SagatQuery::kTraffic, SagatQuery::kGate,
                                      SagatQuery::kAltitude};

}  // namespace

TEST_CASE("the SAGAT ladder: 1 m to the range, each step at most 1.5 times the one below", "[unit]") {
  const auto& ladder = recordings::sagatDistanceLadder();
  CHECK(ladder == kLadder);
  CHECK(ladder.back() == recordings::kSagatRange_m);
  for (std::size_t i = 1; i < ladder.size(); ++i) CHECK(ladder[i] / ladder[i - 1] <= 1.5);
}

TEST_CASE("the SAGAT page: hours wrap, the ladder stops at its ends, none only for obstacle and traffic",
          "[unit]") {
  SagatPage p(askOf(kAll));
  REQUIRE_FALSE(p.done());
  CHECK(p.hour() == 0);  // 12 o'clock
  CHECK(kLadder[p.step()] == 20.0);
  // Obstacle: Left from 12 is 11 o'clock; twelve Rights come back to the same hour.
  press(p, AnswerKey::kLess);
  CHECK(p.hour() == 11);
  press(p, AnswerKey::kMore, 2);
  CHECK(p.hour() == 1);
  press(p, AnswerKey::kMore, 12);
  CHECK(p.hour() == 1);
  // Up past the top: "none within 1000 m", one step above 1000 m, and no further.
  press(p, AnswerKey::kPrevious, 12);
  CHECK(kLadder[p.step()] == 1000.0);
  press(p, AnswerKey::kPrevious, 5);
  CHECK(p.step() == kLadder.size());
  press(p, AnswerKey::kConfirm);
  CHECK(p.current() == 1);
  // Traffic: three hours anticlockwise from 12 (9 o'clock, 270 degrees), down past 1 m stays at 1 m.
  press(p, AnswerKey::kLess, 3);
  press(p, AnswerKey::kNext, 30);
  CHECK(p.step() == 0);
  press(p, AnswerKey::kConfirm);
  // Gate: no bearing (Left / Right do nothing), and its top is 1000 m: a gate is never "none".
  press(p, AnswerKey::kMore, 2);
  CHECK(p.hour() == 0);
  press(p, AnswerKey::kPrevious, 40);
  CHECK(p.step() == kLadder.size() - 1);
  press(p, AnswerKey::kConfirm);
  // Altitude: likewise never "none"; two steps up from 20 m, then "don't know" after all.
  press(p, AnswerKey::kPrevious, 40);
  CHECK(p.step() == kLadder.size() - 1);
  press(p, AnswerKey::kNext, 30);
  CHECK(kLadder[p.step()] == 1.0);
  press(p, AnswerKey::kSkip);
  REQUIRE(p.done());
  checkAnswers(p.answers(),
               {kindOnly(Kind::kNone), value(1.0, 270.0), value(1000.0), kindOnly(Kind::kUnknown)});
  press(p, AnswerKey::kBack);  // once done, keys change nothing
  CHECK(p.done());
}

TEST_CASE("the SAGAT page: back returns to the query before with its choice, confirmed again", "[unit]") {
  SagatPage p(askOf({SagatQuery::kObstacle, SagatQuery::kTraffic, SagatQuery::kAltitude}));
  press(p, AnswerKey::kBack);  // at the first query: stays
  CHECK(p.current() == 0);
  press(p, AnswerKey::kMore, 2);
  press(p, AnswerKey::kPrevious);
  press(p, AnswerKey::kConfirm);  // 2 o'clock, 30 m
  press(p, AnswerKey::kLess);
  press(p, AnswerKey::kSkip);  // traffic: don't know
  press(p, AnswerKey::kBack);  // back to traffic: the 11 o'clock chosen before "don't know" is kept
  CHECK(p.current() == 1);
  CHECK(p.hour() == 11);
  press(p, AnswerKey::kBack);
  CHECK(p.current() == 0);
  CHECK(p.hour() == 2);
  CHECK(kLadder[p.step()] == 30.0);
  press(p, AnswerKey::kPrevious);
  press(p, AnswerKey::kConfirm);  // the obstacle again: 2 o'clock, 40 m
  press(p, AnswerKey::kConfirm);  // traffic now answered: 11 o'clock, 20 m
  CHECK_FALSE(p.done());
  press(p, AnswerKey::kConfirm);  // altitude: 20 m
  REQUIRE(p.done());
  checkAnswers(p.answers(), {value(40.0, 60.0), value(20.0, 330.0), value(20.0)});
  SagatPage empty(askOf({}));
  CHECK(empty.done());
  CHECK(empty.answers().empty());
}

TEST_CASE("the SAGAT page never reads the probe's truth: the same keys, the same answers and picture",
          "[unit]") {
  auto sane = askOf(kAll, 1, 3);
  sane.truth = {{12.0, 90.0}, {std::nullopt, std::nullopt}, {33.0, std::nullopt}, {4.0, std::nullopt}};
  auto garbage = sane;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  garbage.truth = {{nan, nan}, {-1e300, 1e300}};  // not even one per query
  garbage.recent_assist_share = nan;
  garbage.speed_mps = -7.0;
  const std::vector<AnswerKey> keys = {AnswerKey::kMore,   AnswerKey::kPrevious, AnswerKey::kConfirm,
                                       AnswerKey::kLess,   AnswerKey::kSkip,     AnswerKey::kNext,
                                       AnswerKey::kConfirm};
  SagatPage a(sane), b(garbage);
  // The pictures after each key, drawn with a recording fill and the text set by SDL_ttf.
  HudText ta(960, 540), tb(960, 540);
  const auto picture = [](const SagatPage& p, HudText& text) {
    std::vector<std::uint8_t> rgb(960 * 540 * 3, 0);
    std::vector<double> rects;
    text.clear();
    p.draw({48, 27, 912, 513}, 1.0, text,
           [&](double x0, double y0, double x1, double y1, const HudRgb& c, double) {
             rects.insert(rects.end(), {x0, y0, x1, y1, double(c[0]), double(c[1]), double(c[2])});
           });
    text.composite(rgb);
    return std::make_pair(rects, rgb);
  };
  for (const auto k : keys) {
    a.press(k);
    b.press(k);
    CHECK(picture(a, ta) == picture(b, tb));
  }
  CHECK(a.current() == b.current());
  checkAnswers(a.answers(), b.answers());
  checkAnswers(a.answers(),
               {value(30.0, 30.0), kindOnly(Kind::kUnknown), value(15.0), kindOnly(Kind::kUnknown)});
}

namespace {

recordings::Scenario downtown(double duration_s) {
  auto sc = recordings::loadScenario(resolveDataFile("--scenario", "downtown-airways", "scenarios"));
  sc.duration_s = duration_s;
  return sc;
}

std::string picturePath(const std::string& name) {
  const auto dir = fs::temp_directory_path() / "pav_view_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

// At chosen ticks, before the control step (where SagatProbes asks), presses real keys through the X server
// (queued in SDL's events until the page reads them) and asks the window's answerer.
class Prober final : public SessionComponent {
 public:
  using Script = std::function<void(std::int64_t tick, XKeys& keys, LiveView& view)>;
  Prober(LiveView& view, Script script) : view_(view), script_(std::move(script)) {}
  void beforeControl(const TickContext& ctx) override {
    if (!keys_) keys_ = std::make_unique<XKeys>(SDL_GetWindowFromID(view_.windowId()));
    script_(ctx.tick, *keys_, view_);
  }

 private:
  LiveView& view_;
  Script script_;
  std::unique_ptr<XKeys> keys_;
};

void tap(XKeys& keys, SDL_Keycode k, int times = 1) {
  for (int i = 0; i < times; ++i) {
    keys.key(k, true);
    keys.key(k, false);
  }
}

// The pixels of the frame's left and top margins (outside the page's panel, which starts 5 % in) as one
// colour, or none when they differ.
std::optional<std::array<std::uint8_t, 3>> marginColour(const std::vector<std::uint8_t>& rgb, int w, int h) {
  std::optional<std::array<std::uint8_t, 3>> c;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x >= w / 25 && y >= h / 25) continue;
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * w + x);
      const std::array<std::uint8_t, 3> p = {rgb[i], rgb[i + 1], rgb[i + 2]};
      if (!c) c = p;
      if (p != *c) return std::nullopt;
    }
  return c;
}

}  // namespace

TEST_CASE(
    "the SAGAT probe in the window: real key events answer it over a blank screen, a pause for the pacer",
    "[functional]") {
  ensureDisplay();
  const auto sc = downtown(0.6);
  const World world = buildWorld(sc);
  auto sensor = makeSensor(sc, world);
  OdePlant plant(sc, world);
  input::SdlEventPump pump;
  input::KeyboardPilot pilot(pump, input::KeyboardConfig{}, sc.vehicle);
  LiveViewOptions lo;
  lo.width = 320;
  lo.height = 180;
  lo.results_wait_s = 0.5;  // the second probe's last query is left unanswered: it gives up then
  LiveView view(sc, world, pump, lo);
  WindowSagatAnswerer answerer(view);
  CHECK(answerer.source() == "window");
  const auto tick = [&](double t) { return static_cast<std::int64_t>(std::llround(t * sc.physics_hz)); };
  std::vector<std::optional<std::vector<SagatAnswer>>> got;
  std::vector<std::uint8_t> flight_frame, page_frame;
  double second_s = 0.0;
  Prober prober(view, [&](std::int64_t k, XKeys& keys, LiveView& v) {
    if (k == tick(0.2)) {
      flight_frame = v.lastFrame();
      tap(keys, SDLK_RIGHT, 2);  // obstacle: 2 o'clock, one step up from 20 m
      tap(keys, SDLK_UP);
      tap(keys, SDLK_RETURN);
      tap(keys, SDLK_LEFT);  // traffic: 11 o'clock, two steps down (10 m)
      tap(keys, SDLK_DOWN, 2);
      tap(keys, SDLK_RETURN);
      tap(keys, SDLK_BACKSPACE);  // gate: back to traffic, one step up after all (15 m)
      tap(keys, SDLK_UP);
      tap(keys, SDLK_RETURN);
      tap(keys, SDLK_UP);  // gate: 30 m
      tap(keys, SDLK_RETURN);
      tap(keys, SDLK_ESCAPE);  // altitude: don't know
      got.push_back(answerer.answer(askOf(kAll, 0, 3)));
      page_frame = v.lastFrame();
    } else if (k == tick(0.3)) {
      tap(keys, SDLK_UP, 14);  // obstacle: past 1000 m, "none"
      tap(keys, SDLK_RETURN);
      const auto t0 = std::chrono::steady_clock::now();
      got.push_back(answerer.answer(askOf({SagatQuery::kObstacle, SagatQuery::kGate}, 1, 3)));
      second_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } else if (k == tick(0.4)) {
      SDL_Event e;  // the window closed while the page is up (no window manager under Xvfb to click)
      SDL_zero(e);
      e.type = SDL_QUIT;
      SDL_PushEvent(&e);
      got.push_back(answerer.answer(askOf({SagatQuery::kAltitude}, 2, 3)));
    }
  });
  struct Paced final : SessionComponent {
    RealTimePacer pacer;
    void onFrame(const recordings::Frame& f) override { pacer(f.t_s); }
  } paced;
  PumpSdlEvents pumping(pump);
  std::vector<SessionComponent*> comps{&prober, &pumping, &view, &paced};
  SessionParts parts{sc, world, *sensor, plant, &pilot, comps};
  parts.keep_frames = true;
  const auto s = runSession(parts);
  REQUIRE(got.size() == 3);
  REQUIRE(got[0]);
  checkAnswers(*got[0], {value(30.0, 60.0), value(15.0, 330.0), value(30.0), kindOnly(Kind::kUnknown)});
  // The wait ran out on the gate: the obstacle's "none" kept, the gate "don't know".
  REQUIRE(got[1]);
  checkAnswers(*got[1], {kindOnly(Kind::kNone), kindOnly(Kind::kUnknown)});
  CHECK(second_s >= 0.5);
  CHECK_FALSE(got[2]);                // closed: not answered
  CHECK(s.frames.back().t_s < 0.45);  // and the flight ended there
  // Each freeze is one of the window's pauses: the pacer's restarts after them are not lag (fly's warning
  // counts overruns beyond the pauses); the 0.5 s freeze surely restarted it.
  CHECK(view.pauses() == 3);
  CHECK(paced.pacer.overruns() >= 1);
  CHECK(paced.pacer.overruns() <= view.pauses());
  // Blanked: the flight's frame (sky, HUD) is gone; outside the panel one dark colour.
  REQUIRE(page_frame.size() == flight_frame.size());
  const auto p = std::to_string(::getpid());
  writeRgbPng(picturePath(p + "_sagat-window-320x180.png"), page_frame, 320, 180);
  const auto blank = marginColour(page_frame, 320, 180);
  REQUIRE(blank);
  CHECK(std::max({(*blank)[0], (*blank)[1], (*blank)[2]}) < 40);
  CHECK_FALSE(marginColour(flight_frame, 320, 180) == blank);
}

TEST_CASE("the SAGAT page at two window sizes (pictures for a person to look at)", "[functional]") {
  // Headless, the renderer the window draws with: the obstacle's dial at 2 o'clock and 30 m, the gate's
  // distance alone, and "none" (docs/view.md).
  const auto sc = downtown(1.0);
  const World world = buildWorld(sc);
  for (const auto& [W, H] : std::vector<std::pair<int, int>>{{960, 540}, {1920, 1080}}) {
    ViewRenderer r(sc, world, W, H);
    REQUIRE(r.hasText());
    SagatPage page(askOf(kAll, 1, 3));
    press(page, AnswerKey::kMore, 2);
    press(page, AnswerKey::kPrevious);
    std::vector<std::uint8_t> rgb;
    const std::string size = std::to_string(W) + "x" + std::to_string(H);
    r.renderSagat(page, rgb);
    REQUIRE(rgb.size() == static_cast<std::size_t>(W) * H * 3);
    writeRgbPng(picturePath("sagat-obstacle-" + size + ".png"), rgb, W, H);
    press(page, AnswerKey::kConfirm);
    press(page, AnswerKey::kPrevious, 20);
    r.renderSagat(page, rgb);
    writeRgbPng(picturePath("sagat-none-" + size + ".png"), rgb, W, H);
    press(page, AnswerKey::kConfirm);
    r.renderSagat(page, rgb);
    writeRgbPng(picturePath("sagat-gate-" + size + ".png"), rgb, W, H);
    CHECK(marginColour(rgb, W, H));
  }
}

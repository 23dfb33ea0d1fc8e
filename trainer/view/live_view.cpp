#include "trainer/view/live_view.hpp"

#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <stdexcept>

#include "recordings/scenario/config_error.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/view/questionnaire.hpp"
#include "trainer/view/sagat_page.hpp"
#include "trainer/view/view_renderer.hpp"

namespace pav::trainer {

bool displayAvailable() {
  const auto set = [](const char* v) {
    const char* s = std::getenv(v);
    return s && *s;
  };
  return set("DISPLAY") || set("WAYLAND_DISPLAY") || set("SDL_VIDEODRIVER");
}

std::pair<double, std::string> parseScreenshotAt(const std::string& text) {
  const auto colon = text.find(':');
  const auto bad = [&](const std::string& rule) {
    return recordings::ConfigError("(command line)", "--screenshot-at", text, rule);
  };
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw bad("must be T:FILE.png (simulated seconds, then the PNG to write)");
  const std::string t = text.substr(0, colon), file = text.substr(colon + 1);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v) || v < 0)
    throw bad("T must be a number of seconds >= 0");
  if (file.size() < 5 || file.substr(file.size() - 4) != ".png") throw bad("FILE must end in .png");
  return {v, file};
}

namespace {

// The window's phases: each reads its own keys and buttons.
enum class Phase { kFlying, kResults, kPlayback, kQuestionnaire, kSagat };

// What a key or a pad button asks for. Flying: pause, reset, assist, haptics, view, quit, the radar's zoom,
// the flight mode;
// the results screen: retry, replay, quit; the playback: pause, seek, speed, view, jump between events, to
// the start, quit (back to the results).
enum class Action {
  kPause,
  kReset,
  kAssist,
  kHaptics,
  kView,
  kQuit,
  kZoomIn,
  kZoomOut,
  kFlightMode,
  kRetry,
  kReplay,
  kBack5s,
  kAhead5s,
  kSlower,
  kFaster,
  kNextEvent,
  kPreviousEvent,
  kStart
};

enum class Device { kKey, kPad };

struct Binding {
  Phase phase;
  Device device;
  int code;  // an SDL_Keycode or an SDL_GameControllerButton
  Action action;
};

using A = Action;
constexpr Phase kF = Phase::kFlying, kR = Phase::kResults, kP = Phase::kPlayback;
constexpr Device kKey = Device::kKey, kPad = Device::kPad;
// Every key and button of the window (docs/view.md).
constexpr Binding kBindings[] = {
    {kF, kKey, SDLK_p, A::kPause},
    {kF, kKey, SDLK_SPACE, A::kPause},
    {kF, kKey, SDLK_r, A::kReset},
    {kF, kKey, SDLK_BACKSPACE, A::kReset},
    {kF, kKey, SDLK_g, A::kAssist},
    {kF, kKey, SDLK_h, A::kHaptics},
    {kF, kKey, SDLK_v, A::kView},
    {kF, kKey, SDLK_TAB, A::kView},
    {kF, kKey, SDLK_ESCAPE, A::kQuit},
    {kF, kKey, SDLK_q, A::kQuit},
    {kF, kKey, SDLK_EQUALS, A::kZoomIn},
    {kF, kKey, SDLK_PLUS, A::kZoomIn},
    {kF, kKey, SDLK_KP_PLUS, A::kZoomIn},
    {kF, kKey, SDLK_RIGHTBRACKET, A::kZoomIn},
    {kF, kKey, SDLK_MINUS, A::kZoomOut},
    {kF, kKey, SDLK_KP_MINUS, A::kZoomOut},
    {kF, kKey, SDLK_LEFTBRACKET, A::kZoomOut},
    {kF, kKey, SDLK_m, A::kFlightMode},
    {kF, kPad, SDL_CONTROLLER_BUTTON_START, A::kPause},
    {kF, kPad, SDL_CONTROLLER_BUTTON_BACK, A::kReset},
    {kF, kPad, SDL_CONTROLLER_BUTTON_Y, A::kAssist},
    {kF, kPad, SDL_CONTROLLER_BUTTON_X, A::kHaptics},
    {kF, kPad, SDL_CONTROLLER_BUTTON_LEFTSHOULDER, A::kView},
    {kF, kPad, SDL_CONTROLLER_BUTTON_RIGHTSHOULDER, A::kView},
    {kF, kPad, SDL_CONTROLLER_BUTTON_GUIDE, A::kQuit},
    {kF, kPad, SDL_CONTROLLER_BUTTON_A, A::kFlightMode},
    {kR, kKey, SDLK_r, A::kRetry},
    {kR, kKey, SDLK_RETURN, A::kRetry},
    {kR, kKey, SDLK_p, A::kReplay},
    {kR, kKey, SDLK_SPACE, A::kReplay},
    {kR, kKey, SDLK_q, A::kQuit},
    {kR, kKey, SDLK_ESCAPE, A::kQuit},
    {kR, kPad, SDL_CONTROLLER_BUTTON_A, A::kRetry},
    {kR, kPad, SDL_CONTROLLER_BUTTON_Y, A::kReplay},
    {kR, kPad, SDL_CONTROLLER_BUTTON_B, A::kQuit},
    {kR, kPad, SDL_CONTROLLER_BUTTON_GUIDE, A::kQuit},
    {kP, kKey, SDLK_SPACE, A::kPause},
    {kP, kKey, SDLK_p, A::kPause},
    {kP, kKey, SDLK_LEFT, A::kBack5s},
    {kP, kKey, SDLK_RIGHT, A::kAhead5s},
    {kP, kKey, SDLK_LEFTBRACKET, A::kSlower},
    {kP, kKey, SDLK_RIGHTBRACKET, A::kFaster},
    {kP, kKey, SDLK_ESCAPE, A::kQuit},
    {kP, kKey, SDLK_q, A::kQuit},
    {kP, kKey, SDLK_v, A::kView},
    {kP, kKey, SDLK_TAB, A::kView},
    {kP, kKey, SDLK_n, A::kNextEvent},
    {kP, kKey, SDLK_PERIOD, A::kNextEvent},
    {kP, kKey, SDLK_b, A::kPreviousEvent},
    {kP, kKey, SDLK_COMMA, A::kPreviousEvent},
    {kP, kKey, SDLK_HOME, A::kStart},
    {kP, kPad, SDL_CONTROLLER_BUTTON_START, A::kPause},
    {kP, kPad, SDL_CONTROLLER_BUTTON_DPAD_LEFT, A::kBack5s},
    {kP, kPad, SDL_CONTROLLER_BUTTON_DPAD_RIGHT, A::kAhead5s},
    {kP, kPad, SDL_CONTROLLER_BUTTON_DPAD_UP, A::kNextEvent},
    {kP, kPad, SDL_CONTROLLER_BUTTON_DPAD_DOWN, A::kPreviousEvent},
    {kP, kPad, SDL_CONTROLLER_BUTTON_B, A::kQuit},
    {kP, kPad, SDL_CONTROLLER_BUTTON_GUIDE, A::kQuit},
};

// The answer pages' keys and buttons, the TLX's and the SAGAT probe's (their phases read no other).
struct AnswerBinding {
  Device device;
  int code;
  AnswerKey key;
};
constexpr AnswerBinding kAnswerBindings[] = {
    {kKey, SDLK_LEFT, AnswerKey::kLess},
    {kKey, SDLK_RIGHT, AnswerKey::kMore},
    {kKey, SDLK_UP, AnswerKey::kPrevious},
    {kKey, SDLK_DOWN, AnswerKey::kNext},
    {kKey, SDLK_RETURN, AnswerKey::kConfirm},
    {kKey, SDLK_KP_ENTER, AnswerKey::kConfirm},
    {kKey, SDLK_BACKSPACE, AnswerKey::kBack},
    {kKey, SDLK_ESCAPE, AnswerKey::kSkip},
    {kPad, SDL_CONTROLLER_BUTTON_DPAD_LEFT, AnswerKey::kLess},
    {kPad, SDL_CONTROLLER_BUTTON_DPAD_RIGHT, AnswerKey::kMore},
    {kPad, SDL_CONTROLLER_BUTTON_DPAD_UP, AnswerKey::kPrevious},
    {kPad, SDL_CONTROLLER_BUTTON_DPAD_DOWN, AnswerKey::kNext},
    {kPad, SDL_CONTROLLER_BUTTON_A, AnswerKey::kConfirm},
    {kPad, SDL_CONTROLLER_BUTTON_B, AnswerKey::kBack},
    {kPad, SDL_CONTROLLER_BUTTON_GUIDE, AnswerKey::kSkip},
};

std::optional<AnswerKey> answerOf(Device device, int code) {
  for (const auto& b : kAnswerBindings)
    if (b.device == device && b.code == code) return b.key;
  return std::nullopt;
}

std::optional<Action> actionOf(Phase phase, Device device, int code) {
  for (const auto& b : kBindings)
    if (b.phase == phase && b.device == device && b.code == code) return b.action;
  return std::nullopt;
}

}  // namespace

struct LiveView::Impl {
  const recordings::Scenario& sc;
  input::SdlEventPump& pump;
  LiveViewOptions options;
  input::SdlEventPump::Subscription sub;
  bool video_started = false;
  SDL_Window* window = nullptr;
  std::unique_ptr<ViewRenderer> renderer;
  HudTracker tracker;
  std::vector<std::uint8_t> rgb;
  std::chrono::steady_clock::time_point last_draw{};
  bool drawn_once = false, screenshot_done = false;
  std::int64_t frames = 0;
  // What the keys and buttons asked for, applied at the next control tick.
  bool want_reset = false, want_assist_toggle = false, want_haptics_toggle = false, quit = false;
  bool want_flight_mode = false;
  bool closed = false;  // the window's close box (or SDL_QUIT): nobody is there to read a results screen
  std::vector<std::uint8_t> last_flight;  // the flight's last frame, under the results screen
  std::int64_t pauses = 0;                // pauses of the flight, resumed
  bool paused = false;
  // The results screen and the playback read their keys here (the flight's keys are not live then).
  Phase phase = Phase::kFlying;
  std::optional<ResultsChoice> choice;
  bool play_paused = false, play_back = false;
  double play_seek_s = 0.0, play_speed = 1.0;
  int play_jump = 0;                         // N / B: to the next / previous event on the timeline
  std::function<void(AnswerKey)> answering;  // askTlx's or askSagat's page, while it is open
  bool answer_changed = false;

  Impl(const recordings::Scenario& s, const World& w, input::SdlEventPump& p, const LiveViewOptions& o)
      : sc(s), pump(p), options(o), tracker(s) {
    renderer = std::make_unique<ViewRenderer>(s, w, o.width, o.height);
  }

  ~Impl() {
    if (window) SDL_DestroyWindow(window);
    if (video_started) SDL_QuitSubSystem(SDL_INIT_VIDEO);
  }

  void notice(const std::string& s) {
    tracker.state().notice = s;
    tracker.state().notice_until_s = tracker.state().frame.t_s + 2.0;
  }

  // What an action does in the current phase (kBindings gives each phase its own actions): the flight's
  // wait for the next control tick, the results screen's are the choice, the playback's move its clock.
  void apply(Action a) {
    const bool playback = phase == Phase::kPlayback;
    switch (a) {
      case A::kPause: {
        bool& on = playback ? play_paused : paused;
        on = !on;
        break;
      }
      case A::kView:
        tracker.state().mode = nextView(tracker.state().mode);
        if (!playback) notice(std::string("view: ") + viewName(tracker.state().mode));
        break;
      case A::kQuit:
        if (phase == Phase::kResults) {
          choice = ResultsChoice::kQuit;
        } else if (playback) {
          play_back = true;
        } else {
          quit = true;
        }
        break;
      case A::kReset:
        want_reset = true;
        break;
      case A::kAssist:
        want_assist_toggle = true;
        break;
      case A::kHaptics:
        want_haptics_toggle = true;
        break;
      case A::kFlightMode:  // the runner cycles the pilot's mode and records it
        want_flight_mode = true;
        break;
      case A::kZoomIn:
      case A::kZoomOut:
        zoom(a == A::kZoomIn ? 0.5 : 2.0);
        break;
      case A::kRetry:
      case A::kReplay:
        choice = a == A::kRetry ? ResultsChoice::kRetry : ResultsChoice::kReplay;
        break;
      case A::kBack5s:
      case A::kAhead5s:
        play_seek_s += a == A::kBack5s ? -5.0 : 5.0;
        break;
      case A::kSlower:
      case A::kFaster:
        play_speed = std::clamp(a == A::kSlower ? play_speed / 2 : play_speed * 2, 0.125, 8.0);
        break;
      case A::kNextEvent:
      case A::kPreviousEvent:
        play_jump = a == A::kNextEvent ? +1 : -1;
        break;
      case A::kStart:
        play_seek_s = -1e9;
        break;
    }
  }

  // The radar's range: halved (zoom in) or doubled, within [r_soi / 2, 16 r_soi].
  void zoom(double factor) {
    auto& st = tracker.state();
    const double soi = sc.field.r_soi_m > 0 ? sc.field.r_soi_m : 5.0;
    const double now = st.radar_range_m > 0 ? st.radar_range_m : 2.0 * soi;
    st.radar_range_m = std::clamp(now * factor, 0.5 * soi, 16.0 * soi);
    notice(std::string("radar ") + std::to_string(static_cast<int>(std::lround(st.radar_range_m))) + " m");
  }

  // A key or a pad button, read by the phase it comes in.
  void onInput(Device device, int code) {
    if (phase == Phase::kQuestionnaire || phase == Phase::kSagat) {
      if (const auto k = answerOf(device, code); k && answering) {
        answering(*k);
        answer_changed = true;
      }
      return;
    }
    if (const auto a = actionOf(phase, device, code)) apply(*a);
  }

  // The window closed (its close box, or SDL_QUIT): nobody is there to read a results screen.
  void onClosed() {
    quit = closed = true;
    choice = ResultsChoice::kQuit;
    play_back = true;
  }

  void onEvent(const SDL_Event& e) {
    switch (e.type) {
      case SDL_QUIT:
        onClosed();
        break;
      case SDL_WINDOWEVENT:
        if (e.window.event == SDL_WINDOWEVENT_CLOSE) onClosed();
        if (e.window.event == SDL_WINDOWEVENT_EXPOSED && drawn_once) present();
        break;
      case SDL_KEYDOWN:
        if (e.key.repeat == 0) onInput(Device::kKey, e.key.keysym.sym);
        break;
      case SDL_CONTROLLERBUTTONDOWN:
        onInput(Device::kPad, e.cbutton.button);
        break;
      default:
        break;
    }
  }

  void present() {
    SDL_Surface* ws = SDL_GetWindowSurface(window);
    if (!ws || ws->w != renderer->width() || ws->h != renderer->height()) return;
    SDL_ConvertPixels(ws->w, ws->h, SDL_PIXELFORMAT_RGB24, rgb.data(), ws->w * 3, ws->format->format,
                      ws->pixels, ws->pitch);
    SDL_UpdateWindowSurface(window);
  }

  void draw() {
    tracker.state().paused = paused;
    renderer->render(tracker.state(), rgb);
    present();
    drawn_once = true;
    ++frames;
    last_draw = std::chrono::steady_clock::now();
  }
};

LiveView::LiveView(const recordings::Scenario& sc, const World& world, input::SdlEventPump& pump,
                   const LiveViewOptions& options) {
  if (!displayAvailable()) {
    throw recordings::ConfigError("(command line)", "--view", "",
                                  "needs a display to open its window on: DISPLAY is not set (run it on the "
                                  "desktop, or under xvfb-run; headless runs need no --view)");
  }
  impl_ = std::make_unique<Impl>(sc, world, pump, options);
  auto& m = *impl_;
  Impl* self = impl_.get();
  // The subscription first: it starts SDL's events the pump's way (no SDL signal handlers).
  m.sub = pump.subscribe({input::SdlEvents::kWindow, input::SdlEvents::kKeyboard, input::SdlEvents::kPads,
                          input::SdlEvents::kApp},
                         [self](const SDL_Event& e) { self->onEvent(e); });
  // The window shows frames drawn offscreen by OSMesa: its surface must be the X11 framebuffer (XShm), never
  // a GL renderer's texture, so libGL never runs beside OSMesa in this process (they share Mesa's dispatch).
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) {
    throw recordings::ConfigError(
        "(command line)", "--view", "",
        std::string("cannot open a window: no usable display (SDL: ") + SDL_GetError() + ")");
  }
  m.video_started = true;
  // SDL falls back to a windowless driver (offscreen, dummy, evdev) when the display cannot be opened (a
  // stale DISPLAY): the trainee would fly with no window and no keys. Only a driver with windows will do.
  const char* driver = SDL_GetCurrentVideoDriver();
  const std::string name = driver ? driver : "";
  if (name != "x11" && name != "wayland" && name != "kmsdrm") {
    const char* display = std::getenv("DISPLAY");
    throw recordings::ConfigError(
        "(command line)", "--view", "",
        "cannot open a window: no usable display (DISPLAY=" + std::string(display ? display : "") +
            ", SDL's video driver: " + (name.empty() ? "none" : name) +
            ", which has no windows; run it on the desktop, or under xvfb-run)");
  }
  const std::string title = "PAV Trainer - " + sc.name;
  m.window = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options.width,
                              options.height, SDL_WINDOW_SHOWN);
  if (!m.window) throw std::runtime_error(std::string("SDL cannot open the window: ") + SDL_GetError());
  SDL_RaiseWindow(m.window);
}

LiveView::~LiveView() = default;

void LiveView::beforeControl(const TickContext&) {
  auto& m = *impl_;
  if (!m.paused) return;
  // Paused: the simulation waits here (no tick runs), the window stays live.
  m.draw();
  while (m.paused && !m.quit) {
    SDL_Delay(15);
    m.pump.pump();
    if (!m.paused) break;
    const auto now = std::chrono::steady_clock::now();
    if (now - m.last_draw > std::chrono::milliseconds(100)) m.draw();
  }
  m.tracker.state().paused = false;
  ++m.pauses;
}

void LiveView::requestControls(const TickContext&, TickRequests& rq) {
  auto& m = *impl_;
  if (m.want_reset) {
    rq.reset = true;
    m.want_reset = false;
  }
  if (m.want_assist_toggle) {
    rq.assist = !m.tracker.state().assist_on;
    m.want_assist_toggle = false;
  }
  if (m.want_flight_mode) {  // the runner cycles the pilot's mode and records it (a pilot without: nothing)
    rq.next_flight_mode = true;
    m.want_flight_mode = false;
  }
}

void LiveView::afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                            EventSink& events) {
  auto& m = *impl_;
  m.tracker.control(d, f);
  if (m.options.task) m.tracker.state().task = m.options.task();
  if (m.options.flight_mode) m.tracker.state().flight_mode = m.options.flight_mode();
  if (m.want_haptics_toggle) {
    m.want_haptics_toggle = false;
    auto& st = m.tracker.state();
    if (st.haptics_available) {
      st.haptics_on = !st.haptics_on;
      if (m.options.set_haptics) m.options.set_haptics(st.haptics_on);
      events.emit(
          st.haptics_on ? "view_haptics_on" : "view_haptics_off",
          st.haptics_on ? "the pilot turned the haptic devices on" : "the pilot muted the haptic devices");
      m.notice(st.haptics_on ? "haptics on" : "haptics off");
    } else {
      m.notice("no haptics in this session");
    }
  }
  const bool shot = m.options.screenshot_t_s && !m.screenshot_done && ctx.t_s >= *m.options.screenshot_t_s;
  const auto now = std::chrono::steady_clock::now();
  const bool due =
      !m.drawn_once || now - m.last_draw >= std::chrono::duration<double>(1.0 / m.options.max_fps);
  if (shot || due) m.draw();
  if (shot) {
    writeRgbPng(m.options.screenshot_path, m.rgb, m.renderer->width(), m.renderer->height());
    m.screenshot_done = true;
    std::fprintf(stderr, "pavtrainer: screenshot %s (t = %.3f s)\n", m.options.screenshot_path.c_str(),
                 ctx.t_s);
  }
}

void LiveView::onEvent(const recordings::Event& e) {
  impl_->tracker.event(e);
  namespace ev = recordings::events;
  if (e.type == ev::kAssistOn || e.type == ev::kAssistOff)
    impl_->notice(e.type == ev::kAssistOn ? "assist on" : "assist off");
  if (e.type == ev::kVehicleReset) impl_->notice("reset: back to the start");
  if (e.type == ev::kFlightMode) impl_->notice("flight mode: " + recordings::flightModeOfEvent(e));
}

StopRequest LiveView::stopRequest() {
  return impl_->quit ? StopRequest::kComplete : StopRequest::kNone;
}

void LiveView::onSessionEnd(bool) {}

namespace {

// Pumps the window's events until `done`, or until the results wait (when set) runs out since `start`;
// redraws when `dirty` or every 250 ms, so a covered window repaints while it waits for the user.
template <class Impl, class Done, class Dirty, class Draw>
void pumpUntil(Impl& m, std::chrono::steady_clock::time_point start, Done done, Dirty dirty, Draw draw) {
  while (!done()) {
    SDL_Delay(15);
    m.pump.pump();
    const auto now = std::chrono::steady_clock::now();
    if (m.options.results_wait_s &&
        std::chrono::duration<double>(now - start).count() >= *m.options.results_wait_s)
      break;
    if (done()) break;
    if (dirty() || now - m.last_draw > std::chrono::milliseconds(250)) draw();
  }
}

// An answer page (the TLX, the SAGAT probe) until it is done, the window closes or the results wait runs
// out: the window's keys and buttons go to it, and render(rgb) draws it after each.
template <class Impl, class Page, class Render>
void answerPage(Impl& m, Page& page, Phase phase, Render render) {
  m.answering = [&page](AnswerKey k) { page.press(k); };
  m.phase = phase;
  const auto start = std::chrono::steady_clock::now();
  const auto draw = [&] {
    render(m.rgb);
    m.present();
    m.last_draw = std::chrono::steady_clock::now();
    m.answer_changed = false;
  };
  draw();
  pumpUntil(
      m, start, [&] { return page.done() || m.closed; }, [&] { return m.answer_changed; }, draw);
  m.answering = nullptr;
  m.phase = Phase::kFlying;
}

}  // namespace

ResultsChoice LiveView::showResults(const ResultsScreen& results) {
  auto& m = *impl_;
  m.phase = Phase::kResults;
  m.choice.reset();
  if (m.closed) return ResultsChoice::kQuit;  // the window was closed: nobody is there to read it
  const auto start = std::chrono::steady_clock::now();
  // Over the flight's last frame: the session's world is gone once it has ended, so no scene is drawn.
  if (m.last_flight.empty()) m.last_flight = m.rgb;
  const auto draw = [&] {
    m.renderer->renderResults(m.last_flight, results, m.rgb);
    m.present();
    m.last_draw = std::chrono::steady_clock::now();
  };
  draw();
  if (!m.options.results_screenshot_path.empty()) {
    writeRgbPng(m.options.results_screenshot_path, m.rgb, m.renderer->width(), m.renderer->height());
    std::fprintf(stderr, "pavtrainer: results screenshot %s\n", m.options.results_screenshot_path.c_str());
  }
  pumpUntil(
      m, start, [&] { return m.choice.has_value(); }, [] { return false; }, draw);
  m.phase = Phase::kFlying;
  return m.choice.value_or(ResultsChoice::kQuit);
}

std::optional<recordings::Tlx> LiveView::askTlx(bool weighted) {
  auto& m = *impl_;
  if (m.closed) return std::nullopt;
  if (m.last_flight.empty()) m.last_flight = m.rgb;
  TlxQuestionnaire q(weighted);
  answerPage(m, q, Phase::kQuestionnaire,
             [&](std::vector<std::uint8_t>& rgb) { m.renderer->renderQuestionnaire(m.last_flight, q, rgb); });
  if (!q.done() || q.skipped()) return std::nullopt;
  return q.result();
}

std::optional<std::vector<recordings::SagatAnswer>> LiveView::askSagat(const SagatAsk& ask) {
  auto& m = *impl_;
  if (m.closed) return std::nullopt;
  SagatPage page(ask);
  answerPage(m, page, Phase::kSagat,
             [&](std::vector<std::uint8_t>& rgb) { m.renderer->renderSagat(page, rgb); });
  // The simulation waited here as in a pause: the pacer's restart of its clock afterwards is no lag.
  ++m.pauses;
  m.drawn_once = false;  // the flight drawn again at the next tick: the window's picture is the page
  if (m.closed) return std::nullopt;
  return page.answers();
}

std::optional<std::vector<recordings::SagatAnswer>> WindowSagatAnswerer::answer(const SagatAsk& ask) {
  return view_.askSagat(ask);
}

void LiveView::playBack(const recordings::Session& s, const World& world) {
  auto& m = *impl_;
  if (s.frames.empty() || m.closed) return;
  if (m.last_flight.empty()) m.last_flight = m.rgb;
  // A renderer of its own over the world given (the flight's renderer drew a world that is gone); the
  // flight's is let go first: one OSMesa context at a time.
  m.renderer.reset();
  m.renderer = std::make_unique<ViewRenderer>(s.scenario, world, m.options.width, m.options.height);
  m.phase = Phase::kPlayback;
  m.play_paused = false;
  m.play_back = false;
  m.play_seek_s = 0.0;
  m.play_speed = 1.0;
  m.play_jump = 0;
  HudTracker tracker(s.scenario);
  tracker.state().mode = m.tracker.state().mode;
  tracker.state().flight_mode = s.flight_mode;
  PlaybackRadar radar(world, s.scenario.sensor.far_m);  // the points are not recorded: sensed again
  std::size_t sensed = s.frames.size();
  HudTimeline timeline = timelineOf(s);
  std::size_t next_event = 0;
  double t = s.frames.front().t_s;
  const double end = s.frames.back().t_s;
  auto last = std::chrono::steady_clock::now();
  std::size_t i = 0;
  while (!m.play_back && !m.closed) {
    m.pump.pump();
    const auto now = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(now - last).count();
    last = now;
    if (!m.play_paused) t += wall * m.play_speed;
    if (m.play_jump != 0) {
      // To the next (previous) mark more than 0.3 s away, so repeated presses walk the timeline.
      double to = m.play_jump > 0 ? end : s.frames.front().t_s;
      for (const auto& mk : timeline.marks) {
        if (m.play_jump > 0 && mk.t_s > t + 0.3) to = std::min(to, mk.t_s);
        if (m.play_jump < 0 && mk.t_s < t - 0.3) to = std::max(to, mk.t_s);
      }
      m.play_seek_s = to - t - 0.5;  // half a second before it, to see it come
      m.play_jump = 0;
      m.play_paused = true;
    }
    if (m.play_seek_s != 0.0) {
      t = std::clamp(t + m.play_seek_s, s.frames.front().t_s, end);
      m.play_seek_s = 0.0;
      // Seeking back: the events are followed again from the start (the HUD's counters are rebuilt).
      tracker = HudTracker(s.scenario);
      tracker.state().mode = m.tracker.state().mode;
      tracker.state().flight_mode = s.flight_mode;
      sensed = s.frames.size();
      next_event = 0;
      i = 0;
    }
    tracker.state().mode = m.tracker.state().mode;
    while (i + 1 < s.frames.size() && s.frames[i + 1].t_s <= t) ++i;
    while (next_event < s.events.size() && s.events[next_event].t_s <= s.frames[i].t_s)
      tracker.event(s.events[next_event++]);
    if (sensed != i) {
      radar.sense(s.frames[i], tracker);
      sensed = i;
    }
    auto& st = tracker.state();
    st.frame = s.frames[i];
    st.paused = m.play_paused;
    char b[160];
    std::snprintf(b, sizeof b,
                  "REPLAY x%g%s  [Space] pause  [<-][->] 5s  [B][N] events  [ ] speed  [Esc] back",
                  m.play_speed, m.play_paused ? " paused" : "");
    timeline.now_s = st.frame.t_s;
    timeline.label = b;
    st.timeline = timeline;
    m.renderer->render(st, m.rgb);
    m.present();
    if (t >= end && !m.play_paused) break;
    SDL_Delay(static_cast<Uint32>(std::max(1.0, 1000.0 / m.options.max_fps - 1.0)));
  }
  m.phase = Phase::kFlying;
}

void LiveView::setTask(const HudTask& task) {
  impl_->tracker.state().task = task;
}
const std::vector<std::uint8_t>& LiveView::lastFrame() const {
  return impl_->rgb;
}
int LiveView::width() const {
  return impl_->renderer->width();
}
int LiveView::height() const {
  return impl_->renderer->height();
}
std::int64_t LiveView::pauses() const {
  return impl_->pauses;
}
std::int64_t LiveView::framesDrawn() const {
  return impl_->frames;
}

}  // namespace pav::trainer

namespace pav::trainer {
std::uint32_t LiveView::windowId() const {
  return SDL_GetWindowID(impl_->window);
}
}  // namespace pav::trainer

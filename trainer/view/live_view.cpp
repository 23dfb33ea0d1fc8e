#include "trainer/view/live_view.hpp"

#include <SDL.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "recordings/config_error.hpp"
#include "trainer/render/heatmap.hpp"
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
  bool paused = false;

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

  void onKey(SDL_Keycode k) {
    switch (k) {
      case SDLK_p:
      case SDLK_SPACE:
        paused = !paused;
        break;
      case SDLK_r:
      case SDLK_BACKSPACE:
        want_reset = true;
        break;
      case SDLK_g:
        want_assist_toggle = true;
        break;
      case SDLK_h:
        want_haptics_toggle = true;
        break;
      case SDLK_v:
      case SDLK_TAB:
        tracker.state().mode = nextView(tracker.state().mode);
        notice(std::string("view: ") + viewName(tracker.state().mode));
        break;
      case SDLK_ESCAPE:
      case SDLK_q:
        quit = true;
        break;
      default:
        break;
    }
  }

  // Pad buttons (a mapped gamepad): Start pause, Back reset, Y assist, X haptics, shoulders view, Guide quit.
  void onButton(int b) {
    switch (b) {
      case SDL_CONTROLLER_BUTTON_START:
        paused = !paused;
        break;
      case SDL_CONTROLLER_BUTTON_BACK:
        want_reset = true;
        break;
      case SDL_CONTROLLER_BUTTON_Y:
        want_assist_toggle = true;
        break;
      case SDL_CONTROLLER_BUTTON_X:
        want_haptics_toggle = true;
        break;
      case SDL_CONTROLLER_BUTTON_LEFTSHOULDER:
      case SDL_CONTROLLER_BUTTON_RIGHTSHOULDER:
        tracker.state().mode = nextView(tracker.state().mode);
        notice(std::string("view: ") + viewName(tracker.state().mode));
        break;
      case SDL_CONTROLLER_BUTTON_GUIDE:
        quit = true;
        break;
      default:
        break;
    }
  }

  void onEvent(const SDL_Event& e) {
    switch (e.type) {
      case SDL_QUIT:
        quit = true;
        break;
      case SDL_WINDOWEVENT:
        if (e.window.event == SDL_WINDOWEVENT_CLOSE) quit = true;
        if (e.window.event == SDL_WINDOWEVENT_EXPOSED && drawn_once) present();
        break;
      case SDL_KEYDOWN:
        if (e.key.repeat == 0) onKey(e.key.keysym.sym);
        break;
      case SDL_CONTROLLERBUTTONDOWN:
        onButton(e.cbutton.button);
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
}

void LiveView::afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                            EventSink& events) {
  auto& m = *impl_;
  m.tracker.control(d, f);
  if (m.options.task) m.tracker.state().task = m.options.task();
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
}

StopRequest LiveView::stopRequest() {
  return impl_->quit ? StopRequest::kComplete : StopRequest::kNone;
}

void LiveView::onSessionEnd(bool) {}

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
std::int64_t LiveView::framesDrawn() const {
  return impl_->frames;
}

}  // namespace pav::trainer

namespace pav::trainer {
std::uint32_t LiveView::windowId() const {
  return SDL_GetWindowID(impl_->window);
}
}  // namespace pav::trainer

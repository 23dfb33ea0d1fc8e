#include "x_keys.hpp"

#include <SDL.h>
#include <SDL_syswm.h>
#include <X11/Xlib.h>
#include <X11/extensions/XTest.h>
#include <X11/keysym.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

namespace pav::trainer {

static_assert(std::is_same_v<SDL_Keycode, std::int32_t>, "x_keys.hpp passes keys as int32");

namespace {

Display* dpy(void* d) {
  return static_cast<Display*>(d);
}

// The X keysym of an SDL keycode: SDL's keycodes of printable keys are their characters, as are X's keysyms
// for Latin-1; the others the tests use, by name.
KeySym keysymOf(SDL_Keycode k) {
  if (k >= 0x20 && k < 0x7F) return static_cast<KeySym>(k);
  switch (k) {
    case SDLK_UP:
      return XK_Up;
    case SDLK_DOWN:
      return XK_Down;
    case SDLK_LEFT:
      return XK_Left;
    case SDLK_RIGHT:
      return XK_Right;
    case SDLK_RETURN:
      return XK_Return;
    case SDLK_ESCAPE:
      return XK_Escape;
    case SDLK_BACKSPACE:
      return XK_BackSpace;
    default:
      throw std::runtime_error(std::string("XKeys: no X keysym for SDL key ") + SDL_GetKeyName(k));
  }
}

int g_x_error = 0;
int recordError(Display*, XErrorEvent* e) {
  g_x_error = e->error_code;
  return 0;
}

// True once SDL's keyboard state has the key as wanted, pumping SDL's events (they stay queued) meanwhile.
bool sdlSees(SDL_Keycode k, bool down, double timeout_s) {
  const SDL_Scancode sc = SDL_GetScancodeFromKey(k);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    SDL_PumpEvents();
    if ((SDL_GetKeyboardState(nullptr)[sc] != 0) == down) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

pid_t g_xvfb = -1;
void stopXvfb() {
  if (g_xvfb > 0) {
    ::kill(g_xvfb, SIGTERM);
    ::waitpid(g_xvfb, nullptr, 0);
  }
}

}  // namespace

void ensureDisplay() {
  static bool done = false;
  if (done) return;
  done = true;
  if (const char* d = std::getenv("DISPLAY"); d && *d) return;
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("ensureDisplay: pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("ensureDisplay: fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    // Dies with the test process and holds none of ctest's pipes: a crashed test cannot leave an Xvfb that
    // keeps ctest waiting for its output.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (const int null_fd = ::open("/dev/null", O_WRONLY); null_fd >= 0) {
      ::dup2(null_fd, 1);
      ::dup2(null_fd, 2);
    }
    const std::string fd = std::to_string(fds[1]);
    ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp",
             static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  g_xvfb = pid;
  std::atexit(stopXvfb);
  std::string number;
  char c;
  while (::read(fds[0], &c, 1) == 1 && c != '\n') number += c;
  ::close(fds[0]);
  if (number.empty())
    throw std::runtime_error("ensureDisplay: Xvfb (Debian package xvfb) did not report a display");
  ::setenv("DISPLAY", (":" + number).c_str(), 1);
}

XKeys::XKeys(SDL_Window* window) : window_(window) {
  SDL_SysWMinfo info;
  SDL_VERSION(&info.version);
  if (!window || !SDL_GetWindowWMInfo(window, &info) || info.subsystem != SDL_SYSWM_X11)
    throw std::runtime_error("XKeys: the SDL window is not an X11 window (SDL_VIDEODRIVER=" +
                             std::string(SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "none") +
                             "): real key events need an X server such as Xvfb");
  const char* name = std::getenv("DISPLAY");
  display_ = XOpenDisplay(nullptr);
  if (!display_)
    throw std::runtime_error(std::string("XKeys: cannot open the X display DISPLAY=") + (name ? name : ""));
  int event_base = 0, error_base = 0, major = 0, minor = 0;
  if (!XTestQueryExtension(dpy(display_), &event_base, &error_base, &major, &minor)) {
    XCloseDisplay(dpy(display_));
    display_ = nullptr;
    throw std::runtime_error(std::string("XKeys: the X server on DISPLAY=") + (name ? name : "") +
                             " has no XTEST extension (Xvfb has it unless started with -extension XTEST)");
  }
  // No window manager under Xvfb: the focus is PointerRoot, so the window gets the keys only with the pointer
  // over it. Give it the focus outright, and check the server took it.
  const Window w = info.info.x11.window;
  x_window_ = w;
  g_x_error = 0;
  XErrorHandler old = XSetErrorHandler(recordError);
  XRaiseWindow(dpy(display_), w);
  XSetInputFocus(dpy(display_), w, RevertToPointerRoot, CurrentTime);
  XSync(dpy(display_), False);
  XSetErrorHandler(old);
  Window focus = 0;
  int revert = 0;
  XGetInputFocus(dpy(display_), &focus, &revert);
  if (g_x_error != 0 || focus != w) {
    XCloseDisplay(dpy(display_));
    display_ = nullptr;
    throw std::runtime_error("XKeys: the SDL window did not take the X input focus (X error " +
                             std::to_string(g_x_error) + ")");
  }
}

XKeys::~XKeys() {
  if (later_.joinable()) later_.join();
  if (!display_) return;
  for (const std::int32_t k : std::set<std::int32_t>(held_)) send(k, false);
  XSync(dpy(display_), False);
  XCloseDisplay(dpy(display_));
}

namespace {

KeyCode keycodeOf(Display* d, SDL_Keycode k) {
  const KeyCode code = XKeysymToKeycode(d, keysymOf(k));
  if (code == 0)
    throw std::runtime_error(std::string("XKeys: the X keymap has no key for ") + SDL_GetKeyName(k));
  return code;
}

// True once SDL's queue holds the window's SDL_WINDOWEVENT_CLOSE, pumping SDL's events (they stay queued).
bool sdlHasClose(SDL_Window* window, double timeout_s) {
  const Uint32 id = SDL_GetWindowID(window);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::array<SDL_Event, 256> queued;
  for (;;) {
    SDL_PumpEvents();
    const int n = SDL_PeepEvents(queued.data(), static_cast<int>(queued.size()), SDL_PEEKEVENT,
                                 SDL_WINDOWEVENT, SDL_WINDOWEVENT);
    for (int i = 0; i < n; ++i)
      if (queued[static_cast<std::size_t>(i)].window.event == SDL_WINDOWEVENT_CLOSE &&
          queued[static_cast<std::size_t>(i)].window.windowID == id)
        return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace

void XKeys::send(std::int32_t k, bool down) {
  const KeyCode code = keycodeOf(dpy(display_), k);
  XTestFakeKeyEvent(dpy(display_), code, down ? True : False, CurrentTime);
  XFlush(dpy(display_));
  if (down)
    held_.insert(k);
  else
    held_.erase(k);
}

void XKeys::key(std::int32_t k, bool down) {
  send(k, down);
  XSync(dpy(display_), False);  // the server has processed it: the event is on its way to SDL's connection
  if (!sdlSees(k, down, 2.0))
    throw std::runtime_error(std::string("XKeys: the ") + (down ? "press" : "release") + " of " +
                             SDL_GetKeyName(k) + " sent through XTEST did not reach the SDL window in 2 s " +
                             "(has it the focus?)");
  if (SDL_GetKeyboardFocus() != window_)
    throw std::runtime_error(std::string("XKeys: SDL saw ") + SDL_GetKeyName(k) +
                             " but its keyboard focus is not the window the keys are for");
}

void XKeys::tap(std::int32_t k) {
  key(k, true);
  key(k, false);
}

void XKeys::tapLater(std::int32_t k, double delay_s) {
  joinLater();
  const KeyCode code = keycodeOf(dpy(display_), k);
  // Its own connection (this one belongs to the test's thread; libX11 1.8 locks its displays by itself),
  // opened here so that a failure throws now rather than leave the test waiting for a key that never comes.
  Display* d = XOpenDisplay(DisplayString(dpy(display_)));
  if (!d)
    throw std::runtime_error(std::string("XKeys: the delayed tap cannot open the X display ") +
                             DisplayString(dpy(display_)));
  later_ = std::thread([d, code, delay_s] {
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    XTestFakeKeyEvent(d, code, True, CurrentTime);
    XTestFakeKeyEvent(d, code, False, CurrentTime);
    XSync(d, False);
    XCloseDisplay(d);
  });
}

void XKeys::joinLater() {
  if (later_.joinable()) later_.join();
}

void XKeys::closeBox() {
  Display* d = dpy(display_);
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.window = x_window_;
  e.xclient.message_type = XInternAtom(d, "WM_PROTOCOLS", False);
  e.xclient.format = 32;
  e.xclient.data.l[0] = static_cast<long>(XInternAtom(d, "WM_DELETE_WINDOW", False));
  e.xclient.data.l[1] = CurrentTime;
  // No event mask: the server delivers it to the client that made the window, SDL's connection, as it does a
  // window manager's.
  if (XSendEvent(d, x_window_, False, NoEventMask, &e) == 0)
    throw std::runtime_error("XKeys: the X server refused the WM_DELETE_WINDOW message");
  XSync(d, False);
  if (!sdlHasClose(window_, 2.0))
    throw std::runtime_error(
        "XKeys: the WM_DELETE_WINDOW message sent through the X server made no SDL_WINDOWEVENT_CLOSE for the "
        "window in 2 s");
}

}  // namespace pav::trainer

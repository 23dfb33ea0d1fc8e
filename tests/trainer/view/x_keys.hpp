// The window tests' display (their own Xvfb), and real input for them: key presses and releases sent to the X
// server through its XTEST extension, which delivers them to the focused window as a keyboard would, and the
// close box's message as a window manager sends it (a WM_DELETE_WINDOW ClientMessage through the server). The
// X11 headers stay in x_keys.cpp (their macros, None, Status, Bool, clash with Eigen and Catch), SDL's too (a
// key is SDL's SDL_Keycode, an int32: SDLK_UP, SDLK_w).
#pragma once

#include <cstdint>
#include <set>
#include <thread>

struct SDL_Window;

namespace pav::trainer {

/// A virtual X display for this process (and the programs it starts) unless it already has one (DISPLAY).
/// Xvfb picks a free display number itself and reports it (-displayfd), so parallel test processes never
/// collide (xvfb-run -a guesses a free number from lock files, and two starting together can pick the same
/// one). Throws std::runtime_error when Xvfb does not start.
void ensureDisplay();

class XKeys {
 public:
  /// Connects to the window's X display (SDL's own) and gives the window the input focus; throws
  /// std::runtime_error with the reason when SDL is not on X11, the display cannot be opened, it has no
  /// XTEST extension, or the window does not take the focus.
  explicit XKeys(SDL_Window* window);
  ~XKeys();  // releases the keys still held (the X server keeps them down across windows otherwise)
  XKeys(const XKeys&) = delete;
  XKeys& operator=(const XKeys&) = delete;

  /// Presses or releases the key, then waits (up to 2 s, pumping SDL's events) until SDL's keyboard state
  /// shows it: the event went through the X server to this window. Throws std::runtime_error when it does
  /// not arrive. The SDL events it produced stay in SDL's queue for the program's own pump.
  void key(std::int32_t k, bool down);
  /// A press and its release (key twice): what a person's tap leaves in SDL's queue.
  void tap(std::int32_t k);

  /// A tap of the key `delay_s` from now, sent from a thread of its own on its own X connection while the
  /// test's thread waits in the program (a paused window's loop): nothing waits for SDL to see it. One at a
  /// time; throws std::runtime_error when the connection cannot be opened.
  void tapLater(std::int32_t k, double delay_s);
  /// Waits until tapLater's tap has been sent (the destructor waits too).
  void joinLater();

  /// The window's close box as a window manager reports a click on it: a WM_PROTOCOLS ClientMessage with
  /// WM_DELETE_WINDOW sent through the X server to the window. Waits (up to 2 s, pumping SDL's events) until
  /// SDL has queued the SDL_WINDOWEVENT_CLOSE it makes of it; throws std::runtime_error when it does not.
  void closeBox();

 private:
  void send(std::int32_t k, bool down);
  void* display_ = nullptr;  // Display*
  SDL_Window* window_;
  unsigned long x_window_ = 0;  // the X11 Window (an XID) under window_
  std::set<std::int32_t> held_;
  std::thread later_;
};

}  // namespace pav::trainer

// The one place that takes events off SDL's queue. SDL has a single queue per
// process: whoever calls SDL_PollEvent drains everybody's events, so a pad
// that polled for itself would starve a window or another device. Subsystems
// subscribe to the groups of event types that are theirs; pump() hands each
// event to every subscriber of its group. SDL's headers stay in the .cpp files
// (subscribers that read an event include SDL themselves).
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <vector>

union SDL_Event;

namespace pav::input {

/// Groups of SDL event types a subsystem can subscribe to.
enum class SdlEvents {
  kPads,      // joystick and game-controller events, device added/removed included (also haptic sticks)
  kWindow,    // display, window and window-manager events
  kKeyboard,  // keys and text input
  kMouse,     // mouse motion, buttons, wheel
  kApp,       // quit and the application life cycle
  kUser,      // SDL_USEREVENT to SDL_LASTEVENT (types from SDL_RegisterEvents)
};

class SdlEventPump {
 public:
  /// Called for each event of a subscribed group, on the thread that pumps. Must not throw (a throw is
  /// caught and counted: the pump runs inside the control tick).
  using Handler = std::function<void(const SDL_Event&)>;

  /// Ends its subscription when destroyed. Move-only; must not outlive the pump.
  class Subscription {
   public:
    Subscription() = default;
    Subscription(Subscription&& other) noexcept;
    Subscription& operator=(Subscription&& other) noexcept;
    Subscription(const Subscription&) = delete;
    Subscription& operator=(const Subscription&) = delete;
    ~Subscription();
    /// Stops delivery now (also safe inside a handler, and twice).
    void reset();

   private:
    friend class SdlEventPump;
    Subscription(SdlEventPump* pump, std::uint64_t id) : pump_(pump), id_(id) {}
    SdlEventPump* pump_ = nullptr;
    std::uint64_t id_ = 0;
  };

  /// No SDL call until the first subscription: a session without SDL devices never starts SDL.
  SdlEventPump();
  ~SdlEventPump();
  SdlEventPump(const SdlEventPump&) = delete;
  SdlEventPump& operator=(const SdlEventPump&) = delete;

  /// Delivers the events of `groups` to `handler` from the next pump() on. The first subscription starts
  /// SDL's event subsystem (without SDL's signal handlers: Ctrl-C stays the trainer's); throws
  /// std::runtime_error if it cannot start.
  [[nodiscard]] Subscription subscribe(std::initializer_list<SdlEvents> groups, Handler handler);

  /// Drains SDL's queue (SDL_PollEvent also refreshes device state): each event goes to every subscriber of
  /// its group, in subscription order; an event no subscriber wants is dropped and counted. Does nothing
  /// without subscribers. Never throws.
  void pump();

  std::int64_t delivered() const { return delivered_; }  // handler calls made
  std::int64_t dropped() const { return dropped_; }      // events no subscriber wanted
  std::int64_t handler_errors() const { return handler_errors_; }

 private:
  struct Entry;
  void unsubscribe(std::uint64_t id);

  std::vector<std::shared_ptr<Entry>> entries_;
  std::uint64_t next_id_ = 1;
  bool sdl_started_ = false;
  std::int64_t delivered_ = 0, dropped_ = 0, handler_errors_ = 0;
};

}  // namespace pav::input

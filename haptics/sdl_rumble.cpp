#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/check.hpp"
#include "haptics/sdl_sinks.hpp"
#include "input/sdl_device.hpp"

namespace pav::haptics {
namespace {

std::uint16_t level(double x) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(x, 0.0, 1.0) * 65535.0));
}

std::string guidOf(SDL_Joystick* js) {
  char buf[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(js), buf, sizeof buf);
  return buf;
}

}  // namespace

std::pair<std::uint16_t, std::uint16_t> rumbleLevels(const Cue& cue) {
  const double i = std::isfinite(cue.intensity) ? std::clamp(cue.intensity, 0.0, 1.0) : 0.0;
  return {level(i), level(cue.law == Law::kVibration ? i : i * i)};
}

struct RumbleSink::Impl : input::SdlDevice {
  static constexpr Uint32 kSubsystems = SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK | SDL_INIT_EVENTS;
  bool sdl = false;
  input::SdlEventPump::Subscription events;
  RumbleOptions options;
  std::string name, guid;
  bool told_unsupported = false, ended = false;
  std::vector<std::pair<std::uint16_t, std::uint16_t>>* log = nullptr;

  ~Impl() {
    close();
    events.reset();
    if (sdl) SDL_QuitSubSystem(kSubsystems);
  }

  int rumble(std::uint16_t low, std::uint16_t high, Uint32 ms) {
    log->emplace_back(low, high);
    if (instance < 0) return -1;
    return pad ? SDL_GameControllerRumble(pad, low, high, ms) : SDL_JoystickRumble(stick, low, high, ms);
  }

  void onEvent(const SDL_Event& e) {
    if (e.type == SDL_JOYDEVICEREMOVED && e.jdevice.which == instance) {
      rumble(0, 0, 0);  // the motors off, as far as SDL can still reach them
      close();
    } else if (e.type == SDL_JOYDEVICEADDED && instance < 0 && !ended) {
      const int index = e.jdevice.which;  // a device index for ADDED
      char buf[33];
      SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(index), buf, sizeof buf);
      if (guid == buf) open(index);  // the same pad back: rumble resumes from the next tick's cue
    }
  }
};

RumbleSink::RumbleSink(input::SdlEventPump& pump, int index, const RumbleOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->log = &requests_;
  impl_->options = options;
  if (options.duration_ms < 100 || options.duration_ms > 250) {
    core::rejectField("--haptics-rumble duration", std::to_string(options.duration_ms),
                      "must be in [100, 250] ms");
  }
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  if (SDL_InitSubSystem(Impl::kSubsystems) != 0)
    throw std::runtime_error(std::string("SDL could not start its joystick subsystem: ") + SDL_GetError());
  impl_->sdl = true;
  impl_->events = pump.subscribe({input::SdlEvents::kPads},
                                 [impl = impl_.get()](const SDL_Event& e) { impl->onEvent(e); });
  SDL_PumpEvents();
  if (index < 0 || index >= SDL_NumJoysticks()) {
    core::rejectField(
        "--haptics-rumble", std::to_string(index),
        "no such device (" + std::to_string(SDL_NumJoysticks()) + " connected; see pavtrainer devices)");
  }
  if (!impl_->open(index)) {
    core::rejectField("--haptics-rumble", std::to_string(index),
                      std::string("cannot open the device: ") + SDL_GetError());
  }
  const char* n = SDL_JoystickName(impl_->stick);
  impl_->name = n ? n : "";
  impl_->guid = guidOf(impl_->stick);
}

RumbleSink::~RumbleSink() {
  if (!impl_->ended) end(0.0, true);
}

bool RumbleSink::attached() const {
  return impl_->instance >= 0;
}

const std::string& RumbleSink::name() const {
  return impl_->name;
}

void RumbleSink::send(const Cue& cue, double) {
  if (impl_->ended || impl_->instance < 0) return;  // unplugged: nothing to drive until it comes back
  const auto [low, high] = rumbleLevels(cue);
  // Every tick, also when unchanged: SDL drops a repeated value but extends its expiry, so the motors run
  // exactly as long as ticks keep coming (plus duration_ms).
  if (impl_->rumble(low, high, static_cast<Uint32>(impl_->options.duration_ms)) != 0 &&
      !impl_->told_unsupported) {
    impl_->told_unsupported = true;
    std::fprintf(stderr, "pavtrainer: haptics: \"%s\" does not rumble (%s); the cue is recorded only\n",
                 impl_->name.c_str(), SDL_GetError());
  }
}

void RumbleSink::end(double, bool) {
  if (impl_->ended) return;
  impl_->ended = true;
  if (impl_->instance >= 0) impl_->rumble(0, 0, 0);
}

}  // namespace pav::haptics

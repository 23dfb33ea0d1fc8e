#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/check.hpp"
#include "haptics/sdl_sinks.hpp"

namespace pav::haptics {
namespace {

std::int16_t coeff(double x) {
  return static_cast<std::int16_t>(std::lround(std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0) * 32767.0));
}

std::string capabilities(unsigned int q) {
  std::string s;
  const auto add = [&](unsigned int bit, const char* name) {
    if (q & bit) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(SDL_HAPTIC_CONSTANT, "constant");
  add(SDL_HAPTIC_SPRING, "spring");
  add(SDL_HAPTIC_DAMPER, "damper");
  add(SDL_HAPTIC_SINE, "sine");
  add(SDL_HAPTIC_LEFTRIGHT, "leftright");
  return s.empty() ? "no effects" : s;
}

}  // namespace

ConstantEffect constantEffect(const Cue& cue) {
  ConstantEffect e;
  const double roll = std::isfinite(cue.axes[0]) ? cue.axes[0] : 0.0;
  const double pitch = std::isfinite(cue.axes[1]) ? cue.axes[1] : 0.0;
  e.dir_x = static_cast<std::int32_t>(std::lround(-roll * 10000.0));
  e.dir_y = static_cast<std::int32_t>(std::lround(pitch * 10000.0));
  e.level = coeff(std::sqrt(roll * roll + pitch * pitch));
  return e;
}

SpringCoefficients springCoefficients(const Cue& cue) {
  SpringCoefficients c;
  const double kx = cue.stiffness[0], ky = cue.stiffness[1];
  (kx > 0 ? c.right_x : c.left_x) = coeff(std::abs(kx));
  (ky > 0 ? c.left_y : c.right_y) = coeff(std::abs(ky));  // +pitch is forward: SDL's -y
  return c;
}

std::vector<std::string> listHapticDevices() {
  std::vector<std::string> out;
  if (SDL_InitSubSystem(SDL_INIT_HAPTIC) != 0) return out;
  for (int i = 0; i < SDL_NumHaptics(); ++i) {
    const char* name = SDL_HapticName(i);
    std::string line = std::to_string(i) + ": " + (name ? name : "?");
    if (SDL_Haptic* h = SDL_HapticOpen(i)) {
      line += " (" + capabilities(SDL_HapticQuery(h)) + ")";
      SDL_HapticClose(h);
    }
    out.push_back(line);
  }
  SDL_QuitSubSystem(SDL_INIT_HAPTIC);
  return out;
}

struct ForceFeedbackSink::Impl {
  bool sdl = false;
  input::SdlEventPump::Subscription events;
  SDL_Haptic* dev = nullptr;
  std::string name;
  unsigned int caps = 0;
  int constant_id = -1, spring_id = -1;
  Uint32 duration_ms = 200;
  bool ended = false, failed = false;

  ~Impl() {
    if (dev) SDL_HapticClose(dev);
    events.reset();
    if (sdl) SDL_QuitSubSystem(SDL_INIT_HAPTIC | SDL_INIT_JOYSTICK);
  }

  void fail(const char* what) {
    if (failed) return;
    failed = true;
    std::fprintf(stderr, "pavtrainer: haptics: \"%s\": %s failed (%s); the cue is recorded only\n",
                 name.c_str(), what, SDL_GetError());
  }

  void playConstant(const ConstantEffect& c) {
    if (constant_id < 0) return;
    SDL_HapticEffect e{};
    e.type = SDL_HAPTIC_CONSTANT;
    e.constant.direction.type = SDL_HAPTIC_CARTESIAN;
    e.constant.direction.dir[0] = c.dir_x;
    e.constant.direction.dir[1] = c.dir_y;
    e.constant.length = duration_ms;  // a stalled session: the force ends by itself
    e.constant.level = c.level;
    if (SDL_HapticUpdateEffect(dev, constant_id, &e) != 0 || SDL_HapticRunEffect(dev, constant_id, 1) != 0)
      fail("the constant effect");
  }

  void playSpring(const SpringCoefficients& k) {
    if (spring_id < 0) return;
    SDL_HapticEffect e{};
    e.type = SDL_HAPTIC_SPRING;
    e.condition.length = duration_ms;
    e.condition.right_sat[0] = e.condition.left_sat[0] = e.condition.right_sat[1] = e.condition.left_sat[1] =
        0xFFFF;
    e.condition.right_coeff[0] = k.right_x;
    e.condition.left_coeff[0] = k.left_x;
    e.condition.right_coeff[1] = k.right_y;
    e.condition.left_coeff[1] = k.left_y;
    if (SDL_HapticUpdateEffect(dev, spring_id, &e) != 0 || SDL_HapticRunEffect(dev, spring_id, 1) != 0)
      fail("the spring condition");
  }
};

ForceFeedbackSink::ForceFeedbackSink(input::SdlEventPump& pump, int index, int duration_ms)
    : impl_(std::make_unique<Impl>()) {
  if (duration_ms < 100 || duration_ms > 250)
    core::rejectField("--haptics-ff duration", std::to_string(duration_ms), "must be in [100, 250] ms");
  impl_->duration_ms = static_cast<Uint32>(duration_ms);
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  if (SDL_InitSubSystem(SDL_INIT_HAPTIC | SDL_INIT_JOYSTICK) != 0)
    throw std::runtime_error(std::string("SDL could not start its haptic subsystem: ") + SDL_GetError());
  impl_->sdl = true;
  // Hot-plug reaches haptic sticks as joystick events; a removed device fails its next update, said once.
  impl_->events = pump.subscribe({input::SdlEvents::kPads}, [](const SDL_Event&) {});
  if (index < 0 || index >= SDL_NumHaptics()) {
    core::rejectField("--haptics-ff", std::to_string(index),
                      "no such haptic device (" + std::to_string(SDL_NumHaptics()) + " found)");
  }
  impl_->dev = SDL_HapticOpen(index);
  if (!impl_->dev)
    core::rejectField("--haptics-ff", std::to_string(index),
                      std::string("cannot open it: ") + SDL_GetError());
  const char* n = SDL_HapticName(index);
  impl_->name = n ? n : "";
  impl_->caps = SDL_HapticQuery(impl_->dev);
  SDL_HapticEffect e{};
  if (impl_->caps & SDL_HAPTIC_CONSTANT) {
    e.type = SDL_HAPTIC_CONSTANT;
    e.constant.direction.type = SDL_HAPTIC_CARTESIAN;
    e.constant.length = impl_->duration_ms;
    impl_->constant_id = SDL_HapticNewEffect(impl_->dev, &e);
  }
  if (impl_->caps & SDL_HAPTIC_SPRING) {
    e = SDL_HapticEffect{};
    e.type = SDL_HAPTIC_SPRING;
    e.condition.length = impl_->duration_ms;
    impl_->spring_id = SDL_HapticNewEffect(impl_->dev, &e);
  }
  if (impl_->constant_id < 0 && impl_->spring_id < 0) {
    core::rejectField("--haptics-ff", std::to_string(index),
                      "\"" + impl_->name + "\" has neither a constant effect nor a spring (" +
                          capabilities(impl_->caps) + "); a rumble pad takes --haptics-rumble");
  }
  // Said once, then the device plays what it has.
  if (impl_->constant_id < 0)
    std::fprintf(
        stderr, "pavtrainer: haptics: \"%s\" has no constant effect: only the stiffness law's spring plays\n",
        impl_->name.c_str());
  if (impl_->spring_id < 0)
    std::fprintf(
        stderr,
        "pavtrainer: haptics: \"%s\" has no spring condition: the stiffness law plays as a constant force\n",
        impl_->name.c_str());
}

ForceFeedbackSink::~ForceFeedbackSink() {
  if (!impl_->ended) end(0.0, true);
}

void ForceFeedbackSink::send(const Cue& cue, double) {
  if (impl_->ended || impl_->failed) return;
  if (cue.law == Law::kStiffness && impl_->spring_id >= 0) {
    impl_->playSpring(springCoefficients(cue));
    return;
  }
  // force; stiffness without a spring (the spring's force at the deflection); vibration as a level along the
  // stick's pitch axis would push it: a vibration cue plays nothing on a force stick (a rumble pad plays it).
  if (cue.law != Law::kVibration) impl_->playConstant(constantEffect(cue));
}

void ForceFeedbackSink::end(double, bool) {
  if (impl_->ended) return;
  impl_->ended = true;
  if (impl_->dev) SDL_HapticStopAll(impl_->dev);
}

}  // namespace pav::haptics

#include "input/keyboard_pilot.hpp"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pav::input {

StickShaping KeyboardConfig::keyboardShaping() {
  StickShaping s;
  s.invert = {false, false, false, false};
  s.deadzone = 0.0;
  s.expo = {0.2, 0.2, 0.0, 0.0};
  return s;
}

std::array<double, 4> keyboardSticks(const std::array<double, 4>& sticks, const std::array<int, 4>& held,
                                     double dt_s, const KeyboardConfig& config) {
  std::array<double, 4> out = sticks;
  for (std::size_t c = 0; c < 4; ++c) {
    const double x = sticks[c];
    if (held[c] != 0) {
      out[c] = std::clamp(x + held[c] * config.rate_per_s * dt_s, -1.0, 1.0);
    } else {
      const double step = config.centre_per_s * dt_s;
      out[c] = std::abs(x) <= step ? 0.0 : x - std::copysign(step, x);
    }
  }
  return out;
}

struct KeyboardPilot::Impl {
  KeyboardConfig config;
  vehicle::VehicleModel model;
  SdlEventPump::Subscription sub;
  // Held state per key: [roll-, roll+, pitch-, pitch+, yaw-, yaw+, thr-, thr+].
  std::array<bool, 8> down{};
  std::array<double, 4> sticks{0, 0, 0, 0};
  FlightMode mode = FlightMode::kAltitude, start_mode = FlightMode::kAltitude;
  FlightModeState mode_state;
  double last_t = 0.0;
  bool started = false;

  static int keyIndex(SDL_Keycode k) {
    switch (k) {
      case SDLK_LEFT:
        return 0;
      case SDLK_RIGHT:
        return 1;
      case SDLK_DOWN:
        return 2;
      case SDLK_UP:
        return 3;
      case SDLK_a:
        return 4;
      case SDLK_d:
        return 5;
      case SDLK_s:
        return 6;
      case SDLK_w:
        return 7;
      default:
        return -1;
    }
  }
  void onEvent(const SDL_Event& e) {
    if (e.type == SDL_KEYDOWN || e.type == SDL_KEYUP) {
      const int i = keyIndex(e.key.keysym.sym);
      if (i >= 0) down[static_cast<std::size_t>(i)] = e.type == SDL_KEYDOWN;
    } else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_FOCUS_LOST) {
      down.fill(false);  // a key released outside the window never sends its key-up
    }
  }
};

KeyboardPilot::KeyboardPilot(SdlEventPump& pump, const KeyboardConfig& config,
                             const vehicle::VehicleModel& model)
    : impl_(std::make_unique<Impl>()) {
  validate(config.shaping);
  if (!(config.rate_per_s > 0) || !(config.centre_per_s >= 0)) {
    throw std::invalid_argument("keyboard: rate_per_s must be > 0 and centre_per_s >= 0");
  }
  impl_->config = config;
  impl_->model = model;
  impl_->mode = impl_->start_mode = config.mode;
  Impl* m = impl_.get();
  impl_->sub =
      pump.subscribe({SdlEvents::kKeyboard, SdlEvents::kWindow}, [m](const SDL_Event& e) { m->onEvent(e); });
}

KeyboardPilot::~KeyboardPilot() = default;

PilotSample KeyboardPilot::sample(std::int64_t, double t_s, const vehicle::VehicleState& state) {
  auto& m = *impl_;
  const double dt = m.started ? std::max(0.0, t_s - m.last_t) : 0.0;
  m.started = true;
  m.last_t = t_s;
  const auto axis = [&](int neg, int pos) {
    return static_cast<int>(m.down[static_cast<std::size_t>(pos)]) -
           static_cast<int>(m.down[static_cast<std::size_t>(neg)]);
  };
  // Roll: +roll is right side down; pitch: + is nose down (forward); yaw: + is a left turn (CCW from above).
  const std::array<int, 4> held{axis(0, 1), axis(2, 3), axis(5, 4), axis(6, 7)};
  m.sticks = keyboardSticks(m.sticks, held, dt, m.config);
  PilotSample out;
  out.raw = m.sticks;
  const double hover = m.model.mass_kg * m.model.gravity_mps2;
  const auto shaped = shapeAxes(out.raw, m.config.shaping);
  const auto manual = stickCommand(shaped, m.config.shaping, m.model.limits, hover);
  out.command = flightModeCommand(m.mode, shaped, manual, state, m.config.mode_params, m.model, m.mode_state);
  return out;
}

PilotInfo KeyboardPilot::info() const {
  char text[512];
  std::snprintf(text, sizeof text,
                "keys: W/S throttle, A/D yaw, arrows pitch and roll, M flight mode; rate %.2f/s, centring "
                "%.2f/s; %s; flight mode %s",
                impl_->config.rate_per_s, impl_->config.centre_per_s, describe(impl_->config.shaping).c_str(),
                flightModeName(impl_->start_mode));
  return {"keyboard", "keyboard", "", text};
}

FlightMode KeyboardPilot::mode() const {
  return impl_->mode;
}

bool KeyboardPilot::setFlightMode(FlightMode mode) {
  impl_->mode = mode;
  impl_->mode_state = {};
  return true;
}

}  // namespace pav::input

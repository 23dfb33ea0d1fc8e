// Cue sinks on SDL devices (SDL's headers stay in sdl_rumble.cpp and sdl_ff.cpp):
//  - RumbleSink: a gamepad's two rumble motors through the GameController API (SDL_GameControllerRumble; a
//    raw joystick through SDL_JoystickRumble), refreshed every control tick with a short duration so the
//    motors stop by themselves when the ticks stop; (0, 0) at the session end, on abort and on unplug.
//  - ForceFeedbackSink: a force-feedback stick through SDL_Haptic: a constant effect whose direction and
//  level
//    follow the cue; a spring condition for the stiffness law where the device has one.
// Both hear hot-plug through the session's one SDL event pump (input/sdl_events.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "haptics/sink.hpp"
#include "input/sdl_events.hpp"

namespace pav::haptics {

/// The motors' levels for a cue: low (the strong, low-frequency motor) = intensity; high (the weak,
/// high-frequency motor) = intensity for vibration (an alert buzzes), intensity squared for force and
/// stiffness (a sharper edge only as the cue nears full scale). 0..0xFFFF, rounded.
std::pair<std::uint16_t, std::uint16_t> rumbleLevels(const Cue& cue);

struct RumbleOptions {
  int duration_ms = 200;  // each refresh's duration, [100, 250]: a stalled session stops the motors by then
};

class RumbleSink final : public CueSink {
 public:
  /// Opens SDL device `index` (as `pavtrainer devices` numbers it) for rumble. Throws std::invalid_argument
  /// naming "--haptics-rumble" for no such device or a duration out of range. pump must outlive the sink.
  RumbleSink(input::SdlEventPump& pump, int index, const RumbleOptions& options = {});
  ~RumbleSink() override;
  RumbleSink(const RumbleSink&) = delete;
  RumbleSink& operator=(const RumbleSink&) = delete;
  void send(const Cue& cue, double t_s) override;
  void end(double t_s, bool aborted) override;

  /// What the sink asked of SDL, in order: (low, high) per call (tests; SDL itself drops repeats).
  const std::vector<std::pair<std::uint16_t, std::uint16_t>>& requests() const { return requests_; }
  bool attached() const;
  const std::string& name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> requests_;
};

/// The constant effect's SDL cartesian direction for a stick force cue (roll +right, pitch +forward): SDL's
/// directions are where the force comes *from*, in joystick axes (x right, y toward the pilot), so a push to
/// the right comes from the left: {-roll, +pitch}. And its level, |(roll, pitch)| clipped to 1, in 0..0x7FFF.
struct ConstantEffect {
  std::int32_t dir_x = 0, dir_y = 0;  // scaled by 10000 (SDL takes any magnitude)
  std::int16_t level = 0;
};
ConstantEffect constantEffect(const Cue& cue);

/// The spring condition's one-sided coefficients for the stiffness law, per joystick axis (x roll, y pitch):
/// the side of the obstacle is resisted. x: +roll is SDL's positive side (right_coeff); y: +pitch (forward)
/// is SDL's negative y (left_coeff). 0..0x7FFF.
struct SpringCoefficients {
  std::int16_t right_x = 0, left_x = 0, right_y = 0, left_y = 0;
};
SpringCoefficients springCoefficients(const Cue& cue);

class ForceFeedbackSink final : public CueSink {
 public:
  /// Opens SDL haptic device `index`. Throws std::invalid_argument naming "--haptics-ff" when there is no
  /// such device or it has neither a constant effect nor a spring. A missing effect is said once on stderr.
  ForceFeedbackSink(input::SdlEventPump& pump, int index, int duration_ms = 200);
  ~ForceFeedbackSink() override;
  ForceFeedbackSink(const ForceFeedbackSink&) = delete;
  ForceFeedbackSink& operator=(const ForceFeedbackSink&) = delete;
  void send(const Cue& cue, double t_s) override;
  void end(double t_s, bool aborted) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The haptic devices SDL sees now: "index: name (constant, spring, ...)" per device.
std::vector<std::string> listHapticDevices();

}  // namespace pav::haptics

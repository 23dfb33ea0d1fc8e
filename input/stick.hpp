// Stick shaping: from raw device axes to a vehicle command. Pure functions
// and plain structs (no SDL), shared by the gamepad pilot and the replay of
// recorded raw input. Order per tick: calibration (centre and range) →
// inversion → radial deadzone per stick → expo → scaling by the limits.
#pragma once

#include <array>
#include <string>

#include "vehicle/command.hpp"

namespace pav::input {

/// Channels of a stick sample, in the order of PilotSample::raw.
enum Channel : int { kRoll = 0, kPitch = 1, kYaw = 2, kThrottle = 3 };

/// Where one raw axis rests and where its stops are, in normalised device units ([-1, 1]).
struct AxisCalibration {
  double min = -1.0;
  double centre = 0.0;
  double max = 1.0;
};

/// How the throttle channel becomes thrust.
enum class ThrottleMode {
  kCentred,   // self-centring stick (gamepads): centre = hover thrust, +1 = max thrust, -1 = zero thrust
  kAbsolute,  // throttle lever: -1 = zero thrust, +1 = max thrust, linear
};

/// Everything between a raw axis and a command channel. Defaults: a mode-2 gamepad.
struct StickShaping {
  std::array<AxisCalibration, 4> calibration{};
  // Both Y axes of an SDL pad read negative when pushed forward: inverted so forward is +pitch, +throttle.
  std::array<bool, 4> invert{false, true, false, true};
  double deadzone = 0.08;  // radial, per physical stick, fraction of full deflection, in [0, 0.5]
  // Channel pairs that share a physical stick (the radial deadzone acts on each pair). Mode 2: right stick
  // roll+pitch, left stick yaw+throttle; mode 1: right stick roll+throttle, left stick yaw+pitch.
  std::array<std::array<int, 2>, 2> sticks{{{kRoll, kPitch}, {kYaw, kThrottle}}};
  std::array<double, 4> expo{0.3, 0.3, 0.2, 0.0};  // out = (1 - e) x + e x^3, e in [0, 1]
  ThrottleMode throttle = ThrottleMode::kCentred;
  double max_tilt_rad = 0.0;        // full roll/pitch stick; 0: the vehicle's limit
  double max_yaw_rate_radps = 0.0;  // full yaw stick; 0: the vehicle's limit

  /// No calibration offset, inversion, deadzone or expo, linear throttle: the inverse of normalised().
  static StickShaping linear();
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const StickShaping& shaping);

/// One axis through its calibration: rest → 0, stops → ±1, clamped to [-1, 1].
double calibrate(double raw, const AxisCalibration& c);

/// Radial deadzone on one stick: |(x, y)| under dz gives (0, 0); above, the magnitude is rescaled from
/// [dz, 1] to [0, 1] along the same direction (no jump at the edge), then each axis clamped to [-1, 1].
std::array<double, 2> radialDeadzone(double x, double y, double dz);

/// Expo curve (1 - e) x + e x^3: slope 1 - e at the centre, ±1 at the stops, monotone for e in [0, 1].
double expo(double x, double e);

/// Raw axes [roll, pitch, yaw, throttle] to shaped stick values in [-1, 1].
std::array<double, 4> shapeAxes(const std::array<double, 4>& raw, const StickShaping& shaping);

/// Shaped stick values to a command (roll, pitch by the tilt limit, yaw rate, thrust by the throttle mode).
vehicle::Command stickCommand(const std::array<double, 4>& shaped, const StickShaping& shaping,
                              const vehicle::CommandLimits& limits, double hover_thrust_n);

/// shapeAxes then stickCommand. Never throws; a NaN axis counts as centred.
vehicle::Command shapeCommand(const std::array<double, 4>& raw, const StickShaping& shaping,
                              const vehicle::CommandLimits& limits, double hover_thrust_n);

/// A one-line description of the shaping (what a session header records next to the mapping).
std::string describe(const StickShaping& shaping);

/// Learns an axis calibration from samples: the extremes seen, and the rest position given explicitly.
class Calibrator {
 public:
  /// The sticks at rest: this sample is the centre.
  void setRest(const std::array<double, 4>& raw);
  /// A sample while the pilot sweeps the sticks to their stops.
  void observe(const std::array<double, 4>& raw);
  /// The calibration learned; throws std::invalid_argument naming the axis if a range is too small to
  /// trust (under 0.2 on either side of the rest) or the rest was never set.
  std::array<AxisCalibration, 4> result() const;

 private:
  bool have_rest_ = false;
  std::array<double, 4> rest_{}, min_{1, 1, 1, 1}, max_{-1, -1, -1, -1};
};

}  // namespace pav::input

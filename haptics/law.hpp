// Haptic cue laws: what the pilot's hand should feel from the avoidance field, per stick axis. Pure Eigen and
// std (no SDL, no sockets, no clock): the tick's F_rep (body FLU), the potential, the time to collision and
// the pilot's stick in; a shaped cue out. Sinks (haptics/sinks.hpp, haptics/udp.hpp) carry it to a device.
//
// Each law computes a target per channel, then one shaping chain (the same for every law) keeps the cue from
// driving oscillation in the pilot-stick loop (AeroHaptix 2024):
//   1 saturation  each channel's target clamped to +-saturation (the `saturated` flag: a target was clipped)
//   2 smoothing   a first-order low-pass, cutoff f_c: y += a (x - y), a = 1 - exp(-2 pi f_c dt), exact for a
//                 target held over the tick (zero-order hold): a step of height h gives h (1 - e^{-2 pi f_c
//                 t}) at the ticks
//   3 slew limit  each tick's change |y_k - y_{k-1}| <= slew_rate dt: the filter's step is clipped, so the
//                 output stays a convex combination of saturated targets (never beyond saturation)
// Channels: `force` the stick force on [roll, pitch, throttle]; `stiffness` the signed extra spring stiffness
// on the same axes; `vibration` one intensity. Docs: haptics/README.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <span>
#include <string>

#include "avoidance/field.hpp"
#include "core/param_info.hpp"

namespace pav::haptics {

// kFilter: the cue is the assist's correction to the pilot's command (the gap between the safe command and
// the pilot's, Zhang, Yang & Khurshid; the safety filter's, assist.mode = filter), as full-scale stick.
enum class Law { kOff = 0, kForce = 1, kStiffness = 2, kVibration = 3, kFilter = 4 };
/// What drives the vibration law's intensity.
enum class VibrationSource { kTimeToCollision, kPotential };

/// "off", "force", "stiffness", "vibration", "filter".
const char* lawName(Law law);
/// The law named; false for an unknown name (out untouched).
bool lawFromName(const std::string& name, Law& out);
const char* vibrationSourceName(VibrationSource source);
bool vibrationSourceFromName(const std::string& name, VibrationSource& out);

/// A scenario's `haptics` section. Cue units: full scale of the device's range, [-1, 1] per axis.
struct HapticsParams {
  Law law = Law::kOff;
  double gain = 1.0;               // cue per normalised input (force / force_full_scale, potential / ...)
  double saturation = 1.0;         // per-channel cap, full scale
  double slew_rate_per_s = 4.0;    // max change per second, full scale per s (0 to 1 in 0.25 s)
  double cutoff_hz = 2.0;          // the smoothing low-pass; below the arm-stick neuromuscular mode (~3-8 Hz)
  double force_full_scale = 10.0;  // |F_rep| component at which gain 1 gives cue 1 (the converter's F_max)
  double potential_full_scale = 10.0;  // potential at which gain 1 gives stiffness / intensity 1
  VibrationSource vibration_source = VibrationSource::kTimeToCollision;
  double ttc_alert_s = 3.0;  // vibration: intensity 0 at this time to collision and beyond ...
  double ttc_full_s = 1.0;   // ... rising linearly to 1 at this one and below
  // What a cue of 1 is on a device (the UDP stream's physical units).
  double device_force_n = 4.0;          // N
  double device_torque_nm = 0.5;        // N m, for a gimbal stick driven in torque
  double device_stiffness_npm = 400.0;  // N/m at stiffness 1
  double device_damping_nspm = 2.0;     // N s/m, sent as is while a law is active
};

/// The numeric parameters described once (key, unit, range), in file order; law and vibration_source are
/// strings and not listed. recordings/json/detail/haptics_json.cpp reads and writes from this list.
template <core::ParamsOf<HapticsParams> P, class V>
void visitParams(P&& p, V& v) {
  using core::ParamInfo;
  using core::Range;
  v(ParamInfo{"gain", "", Range{0.0, 100.0}}, p.gain);
  v(ParamInfo{"saturation", "full scale", Range{0.0, 1.0, true, false}}, p.saturation);
  v(ParamInfo{"slew_rate", "full scale/s", Range{0.0, 1e4, true, false}}, p.slew_rate_per_s);
  v(ParamInfo{"cutoff_hz", "Hz", Range{0.0, 1e4, true, false}}, p.cutoff_hz);
  v(ParamInfo{"force_full_scale", "", Range{0.0, 1e9, true, false}}, p.force_full_scale);
  v(ParamInfo{"potential_full_scale", "", Range{0.0, 1e9, true, false}}, p.potential_full_scale);
  v(ParamInfo{"ttc_alert", "s", Range{0.0, 600.0, true, false}}, p.ttc_alert_s);
  v(ParamInfo{"ttc_full", "s", Range{0.0, 600.0}, "below ttc_alert"}, p.ttc_full_s);
  v(ParamInfo{"device_force", "N", Range{0.0, 1e4}}, p.device_force_n);
  v(ParamInfo{"device_torque", "N m", Range{0.0, 1e4}}, p.device_torque_nm);
  v(ParamInfo{"device_stiffness", "N/m", Range{0.0, 1e6}}, p.device_stiffness_npm);
  v(ParamInfo{"device_damping", "N s/m", Range{0.0, 1e4}}, p.device_damping_nspm);
}

/// Throws std::invalid_argument "haptics.KEY = VALUE: RULE" for a parameter out of range (and ttc_full not
/// below ttc_alert).
void validate(const HapticsParams& params);

/// What a law reads at one control tick.
struct CueInput {
  Eigen::Vector3d F_rep_B = Eigen::Vector3d::Zero();  // eq 13, body FLU
  double potential = 0.0;  // the largest point potential over U; +inf: a point within its braking distance
  double ttc_s = std::numeric_limits<double>::infinity();  // the smallest r / v_vo over approaching points
  std::array<double, 4> stick{0.0, 0.0, 0.0, 0.0};  // the pilot's raw axes [roll, pitch, yaw, throttle]
  // The assist's correction of the last control tick [roll, pitch, throttle], each over the pilot's full
  // range (the filter law's input: + where the assist moved the command to +roll, +pitch, +thrust).
  std::array<double, 3> correction{0.0, 0.0, 0.0};
  bool valid = true;  // false: no usable sensor data this tick; the targets are zero (the cue fades out)
};

/// Cue axes, in the order of Cue::axes: the stick's roll, pitch and throttle channels.
inline constexpr std::array<int, 3> kCueStickChannel{0, 1, 3};

/// One tick's cue.
struct Cue {
  Law law = Law::kOff;
  // The force on the stick, full scale, per axis [roll, pitch, throttle]: + pushes the stick to +roll
  // (right), +pitch (forward), +throttle (up). force: along the avoidance force; stiffness: the extra
  // spring's force at the stick's deflection; vibration: zero.
  std::array<double, 3> axes{0.0, 0.0, 0.0};
  // stiffness law: the extra spring stiffness per axis, full scale, signed by the side it acts on (the side
  // of the obstacle: deflections of that sign are resisted).
  std::array<double, 3> stiffness{0.0, 0.0, 0.0};
  double vibration = 0.0;  // vibration law: intensity in [0, 1]
  double intensity = 0.0;  // what a rumble motor plays, [0, 1]: |axes| (force), max |stiffness|, vibration
  bool saturated = false;  // a target was clipped at the saturation this tick
  bool active = false;     // intensity > 0
};

/// A law with its shaping state (the "data" half; the params are the model). step() never throws.
class HapticLaw {
 public:
  explicit HapticLaw(const HapticsParams& params);
  /// One control tick of dt_s seconds.
  Cue step(const CueInput& in, double dt_s);
  const HapticsParams& params() const { return params_; }

  /// The law's unshaped targets for this input (the channels of the header comment) and whether one was
  /// clipped: the oracle of the tests, and what step() shapes.
  std::array<double, 3> targets(const CueInput& in, bool& saturated) const;

 private:
  HapticsParams params_;
  std::array<double, 3> y_{0.0, 0.0, 0.0};  // the shaped channels
};

/// The potential and time to collision the laws read, over the cloud of the tick: the largest point
/// potential of eq 3 over U and the smallest r / v_vo over the approaching members of U. Only points that can
/// be in U (r < r_soi + v_rel^2 / 2 a_max) are evaluated, each through avoidance::pointField. velocities_B:
/// per point (moving obstacles) or empty (a static world).
struct FieldSummary {
  double potential = 0.0;
  double ttc_s = std::numeric_limits<double>::infinity();
};
FieldSummary summarizeField(const avoidance::FieldParams& field, std::span<const Eigen::Vector3f> points_B,
                            std::span<const Eigen::Vector3f> velocities_B, const Eigen::Vector3d& v_WB_B);

}  // namespace pav::haptics

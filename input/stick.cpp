#include "input/stick.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"

namespace pav::input {
namespace {

using core::rejectField;

constexpr const char* kChannelNames[4] = {"roll", "pitch", "yaw", "throttle"};

double finiteOr0(double v) {
  return std::isfinite(v) ? v : 0.0;
}

}  // namespace

StickShaping StickShaping::linear() {
  StickShaping s;
  s.invert = {false, false, false, false};
  s.deadzone = 0.0;
  s.expo = {0.0, 0.0, 0.0, 0.0};
  s.throttle = ThrottleMode::kAbsolute;
  return s;
}

void validate(const StickShaping& s) {
  for (int i = 0; i < 4; ++i) {
    const std::string name = kChannelNames[i];
    const auto& c = s.calibration[static_cast<std::size_t>(i)];
    if (!(std::isfinite(c.min) && std::isfinite(c.centre) && std::isfinite(c.max) && c.min < c.centre &&
          c.centre < c.max)) {
      rejectField("calibration." + name + ".centre", c.centre,
                  "must lie strictly between min and max (all finite)");
    }
    const double e = s.expo[static_cast<std::size_t>(i)];
    if (!(e >= 0.0 && e <= 1.0)) rejectField("expo." + name, e, "must be in [0, 1]");
  }
  if (!(s.deadzone >= 0.0 && s.deadzone <= 0.5)) rejectField("deadzone", s.deadzone, "must be in [0, 0.5]");
  std::array<int, 4> seen{};
  for (const auto& pair : s.sticks) {
    for (int ch : pair) {
      if (ch < 0 || ch > 3) rejectField("sticks", ch, "must name channels 0..3");
      ++seen[static_cast<std::size_t>(ch)];
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (seen[static_cast<std::size_t>(i)] != 1)
      rejectField("sticks", i, "each channel must be on exactly one stick");
  }
  if (!(std::isfinite(s.max_tilt_rad) && s.max_tilt_rad >= 0.0 && s.max_tilt_rad < 1.5)) {
    rejectField("max_tilt", s.max_tilt_rad, "must be in [0, 1.5) rad (0: the vehicle's limit)");
  }
  if (!(std::isfinite(s.max_yaw_rate_radps) && s.max_yaw_rate_radps >= 0.0)) {
    rejectField("max_yaw_rate", s.max_yaw_rate_radps, "must be >= 0 rad/s (0: the vehicle's limit)");
  }
}

double calibrate(double raw, const AxisCalibration& c) {
  const double x = finiteOr0(raw);
  // Each side of the rest position gets its own scale: real sticks rest off-centre and travel unevenly.
  const double v = x >= c.centre ? (x - c.centre) / (c.max - c.centre) : (x - c.centre) / (c.centre - c.min);
  return std::clamp(v, -1.0, 1.0);
}

std::array<double, 2> radialDeadzone(double x, double y, double dz) {
  const double r = std::hypot(x, y);
  if (r <= dz || r == 0.0) return {0.0, 0.0};
  const double scale = (r - dz) / ((1.0 - dz) * r);
  return {std::clamp(x * scale, -1.0, 1.0), std::clamp(y * scale, -1.0, 1.0)};
}

double expo(double x, double e) {
  return (1.0 - e) * x + e * x * x * x;
}

std::array<double, 4> shapeAxes(const std::array<double, 4>& raw, const StickShaping& s) {
  std::array<double, 4> v{};
  for (std::size_t i = 0; i < 4; ++i) {
    v[i] = calibrate(raw[i], s.calibration[i]);
    if (s.invert[i]) v[i] = -v[i];
  }
  for (const auto& pair : s.sticks) {
    const auto a = static_cast<std::size_t>(pair[0]), b = static_cast<std::size_t>(pair[1]);
    // A throttle lever stays where it is put: no deadzone on it, only an axial one on its partner.
    const bool lever_a = s.throttle == ThrottleMode::kAbsolute && a == kThrottle;
    const bool lever_b = s.throttle == ThrottleMode::kAbsolute && b == kThrottle;
    if (lever_a || lever_b) {
      const std::size_t other = lever_a ? b : a;
      v[other] = radialDeadzone(v[other], 0.0, s.deadzone)[0];
    } else {
      const auto d = radialDeadzone(v[a], v[b], s.deadzone);
      v[a] = d[0];
      v[b] = d[1];
    }
  }
  for (std::size_t i = 0; i < 4; ++i) v[i] = expo(v[i], s.expo[i]);
  return v;
}

vehicle::Command stickCommand(const std::array<double, 4>& shaped, const StickShaping& s,
                              const vehicle::CommandLimits& limits, double hover_thrust_n) {
  const double tilt =
      s.max_tilt_rad > 0.0 ? std::min(s.max_tilt_rad, limits.max_tilt_rad) : limits.max_tilt_rad;
  const double yaw = s.max_yaw_rate_radps > 0.0 ? std::min(s.max_yaw_rate_radps, limits.max_yaw_rate_radps)
                                                : limits.max_yaw_rate_radps;
  vehicle::Command c;
  c.roll_rad = shaped[kRoll] * tilt;
  c.pitch_rad = shaped[kPitch] * tilt;
  c.yaw_rate_radps = shaped[kYaw] * yaw;
  const double u = shaped[kThrottle];
  const double hover = std::clamp(hover_thrust_n, 0.0, limits.max_thrust_n);
  if (s.throttle == ThrottleMode::kCentred) {
    // Piecewise linear so the spring-centred stick rests exactly at hover whatever the thrust margin.
    c.thrust_n = u >= 0.0 ? hover + u * (limits.max_thrust_n - hover) : hover * (1.0 + u);
  } else {
    c.thrust_n = 0.5 * (u + 1.0) * limits.max_thrust_n;
  }
  return c;
}

vehicle::Command shapeCommand(const std::array<double, 4>& raw, const StickShaping& s,
                              const vehicle::CommandLimits& limits, double hover_thrust_n) {
  return stickCommand(shapeAxes(raw, s), s, limits, hover_thrust_n);
}

std::string describe(const StickShaping& s) {
  std::ostringstream o;
  o << "deadzone " << s.deadzone << " (sticks " << kChannelNames[s.sticks[0][0]] << "+"
    << kChannelNames[s.sticks[0][1]] << ", " << kChannelNames[s.sticks[1][0]] << "+"
    << kChannelNames[s.sticks[1][1]] << "); expo";
  for (double e : s.expo) o << " " << e;
  o << "; invert";
  bool any = false;
  for (int i = 0; i < 4; ++i) {
    if (s.invert[static_cast<std::size_t>(i)]) {
      o << " " << kChannelNames[i];
      any = true;
    }
  }
  if (!any) o << " none";
  o << "; throttle " << (s.throttle == ThrottleMode::kCentred ? "centred" : "absolute") << "; calibration";
  for (const auto& c : s.calibration) o << " [" << c.min << " " << c.centre << " " << c.max << "]";
  return o.str();
}

void Calibrator::setRest(const std::array<double, 4>& raw) {
  rest_ = raw;
  have_rest_ = true;
  observe(raw);
}

void Calibrator::observe(const std::array<double, 4>& raw) {
  for (std::size_t i = 0; i < 4; ++i) {
    if (!std::isfinite(raw[i])) continue;
    min_[i] = std::min(min_[i], raw[i]);
    max_[i] = std::max(max_[i], raw[i]);
  }
}

std::array<AxisCalibration, 4> Calibrator::result() const {
  if (!have_rest_) throw std::invalid_argument("calibration: the rest position was never taken");
  std::array<AxisCalibration, 4> out{};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string name = kChannelNames[i];
    if (max_[i] - rest_[i] < 0.2)
      rejectField("calibration." + name + ".max", max_[i], "the stick never moved far enough");
    if (rest_[i] - min_[i] < 0.2)
      rejectField("calibration." + name + ".min", min_[i], "the stick never moved far enough");
    out[i] = {min_[i], rest_[i], max_[i]};
  }
  return out;
}

}  // namespace pav::input

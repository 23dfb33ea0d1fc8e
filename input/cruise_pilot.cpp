#include "input/cruise_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "core/units.hpp"

namespace pav::input {

void validate(const CruisePilotParams& p) {
  const auto check = [](bool ok, const char* field, double value, const char* rule) {
    core::checkField(ok, std::string("pilot.") + field, value, rule);
  };
  // Bounded like the vehicle's initial velocity (recordings/json/scenario_file.cpp): far beyond a drone, far
  // below overflow.
  check(std::isfinite(p.speed_mps) && std::abs(p.speed_mps) <= 1e3, "speed", p.speed_mps,
        "must be in [-1000, 1000] [m/s]");
  check(std::isfinite(p.altitude_m) && p.altitude_m > 0.0 && p.altitude_m <= 1e5, "altitude", p.altitude_m,
        "must be a height in (0, 100000] [m]");
  check(std::isfinite(p.lateral_y_m), "lateral_y", p.lateral_y_m, "must be a number [m]");
  check(std::isfinite(p.max_tilt_rad) && p.max_tilt_rad > 0.0 && p.max_tilt_rad < 1.5, "max_tilt",
        p.max_tilt_rad, "must be in (0, 1.5) [rad]");
  for (double k : {p.k_speed_per_s, p.k_lateral_per_s2, p.k_lateral_per_s, p.k_altitude_per_s2,
                   p.k_altitude_per_s, p.k_heading_per_s}) {
    check(std::isfinite(k) && k >= 0.0, "gains", k, "must be >= 0");
  }
}

vehicle::Command cruisePilot(const CruisePilotParams& p, const vehicle::VehicleModel& model,
                             const vehicle::VehicleState& s) {
  const Eigen::Vector3d rpy = vehicle::eulerRpy(s.q_WB);
  const double yaw = rpy.z();
  // Errors in the heading frame (world rotated by yaw): what the pilot sees ahead and to the side.
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const Eigen::Vector3d v = s.v_WB_W;
  const double v_fwd = c * v.x() + sn * v.y();
  const double v_left = -sn * v.x() + c * v.y();
  const double dy_W = p.lateral_y_m - s.p_WB.y();
  const double a_fwd = p.k_speed_per_s * (p.speed_mps - v_fwd);
  const double a_left = p.k_lateral_per_s2 * (c * dy_W) - p.k_lateral_per_s * v_left;
  const double a_up = p.k_altitude_per_s2 * (p.altitude_m - s.p_WB.z()) - p.k_altitude_per_s * v.z();
  const double g = model.gravity_mps2;

  vehicle::Command cmd;
  cmd.pitch_rad =
      std::clamp(std::atan2(a_fwd, g), -p.max_tilt_rad, p.max_tilt_rad);  // +pitch: nose down, forward
  cmd.roll_rad = std::clamp(std::atan2(-a_left, g), -p.max_tilt_rad, p.max_tilt_rad);  // +roll: toward -y
  cmd.yaw_rate_radps = p.k_heading_per_s * std::remainder(0.0 - yaw, 2.0 * core::kPi);
  const double tilt = std::max(std::cos(rpy.x()) * std::cos(rpy.y()), 0.5);
  cmd.thrust_n = model.mass_kg * std::max(g + a_up, 0.0) / tilt;
  return cmd;
}

vehicle::Command holdHover(const vehicle::VehicleModel& model, const vehicle::VehicleState& state,
                           const Eigen::Vector3d& hold_W) {
  CruisePilotParams p;  // the default loop gains: brake to a stop, hold height and track
  p.speed_mps = 0.0;
  p.altitude_m = hold_W.z();
  p.lateral_y_m = hold_W.y();
  return cruisePilot(p, model, state);
}

PilotSample CruisePilot::sample(std::int64_t, double, const vehicle::VehicleState& state) {
  PilotSample s;
  s.command = cruisePilot(params_, model_, state);
  s.raw = normalised(s.command, model_.limits);
  return s;
}

std::array<double, 4> normalised(const vehicle::Command& c, const vehicle::CommandLimits& l) {
  return {c.roll_rad / l.max_tilt_rad, c.pitch_rad / l.max_tilt_rad, c.yaw_rate_radps / l.max_yaw_rate_radps,
          2.0 * c.thrust_n / l.max_thrust_n - 1.0};
}

}  // namespace pav::input

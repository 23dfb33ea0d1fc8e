#include "input/guidance.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace pav::input {

double headingOf(const vehicle::VehicleState& s) {
  return vehicle::eulerRpy(s.q_WB).z();
}

vehicle::Command accelerationCommand(const vehicle::VehicleModel& model, const vehicle::VehicleState& s,
                                     const Eigen::Vector3d& a_W, double yaw_rate_radps, double max_tilt_rad,
                                     double max_accel_up_mps2) {
  const Eigen::Vector3d rpy = vehicle::eulerRpy(s.q_WB);
  const double c = std::cos(rpy.z()), sn = std::sin(rpy.z());
  const double a_fwd = c * a_W.x() + sn * a_W.y();
  const double a_left = -sn * a_W.x() + c * a_W.y();
  const double g = model.gravity_mps2;
  vehicle::Command cmd;
  // The same small-coupling law as the cruise pilot: each tilt from its own axis against gravity.
  cmd.pitch_rad = std::clamp(std::atan2(a_fwd, g), -max_tilt_rad, max_tilt_rad);
  cmd.roll_rad = std::clamp(std::atan2(-a_left, g), -max_tilt_rad, max_tilt_rad);
  cmd.yaw_rate_radps = yaw_rate_radps;
  const double tilt = std::max(std::cos(rpy.x()) * std::cos(rpy.y()), 0.5);
  cmd.thrust_n = model.mass_kg * std::max(g + std::min(a_W.z(), max_accel_up_mps2), 0.0) / tilt;
  return cmd;
}

vehicle::Command velocityCommand(const vehicle::VehicleModel& model, const vehicle::VehicleState& s,
                                 const Eigen::Vector3d& v_ref_W, double yaw_rate_radps,
                                 const VelocityLoop& loop) {
  const Eigen::Vector3d e = v_ref_W - s.v_WB_W;
  Eigen::Vector3d a(loop.k_velocity_per_s * e.x(), loop.k_velocity_per_s * e.y(),
                    loop.k_vertical_per_s * e.z());
  if (loop.drag_feedforward) {
    // A pilot who knows the vehicle leans into the drag it will meet at the speed it wants: without it a
    // P loop settles short of v_ref by drag / (m k).
    const Eigen::Vector3d drag =
        model.drag_linear_nspm * v_ref_W + model.drag_quadratic_ns2pm2 * v_ref_W.norm() * v_ref_W;
    a += drag / model.mass_kg;
  }
  return accelerationCommand(model, s, a, yaw_rate_radps, loop.max_tilt_rad, loop.max_accel_up_mps2);
}

double yawRateToward(const vehicle::VehicleState& s, const Eigen::Vector3d& v_W, double k, double max_rate) {
  if (std::hypot(v_W.x(), v_W.y()) < 0.3) return 0.0;  // no meaningful direction: hold the heading
  const double err = std::remainder(std::atan2(v_W.y(), v_W.x()) - headingOf(s), 2.0 * core::kPi);
  return std::clamp(k * err, -max_rate, max_rate);
}

}  // namespace pav::input

// The outer loops scripted pilots share: a world-frame acceleration or a
// velocity setpoint becomes an attitude/thrust command for the vehicle's own
// attitude controller (the inner loop). Pure functions of the state.
#pragma once

#include <Eigen/Core>

#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::input {

/// Gains of the velocity loop: a_W = k (v_ref_W - v_WB_W), tilt limited.
struct VelocityLoop {
  double k_velocity_per_s = 1.5;   // horizontal
  double k_vertical_per_s = 2.0;   // vertical
  double max_tilt_rad = 0.35;      // the pilot's own stick limit
  double max_accel_up_mps2 = 4.0;  // thrust margin it uses; down is limited by gravity anyway
  bool drag_feedforward = true;    // add the model's drag at v_ref: holds the speed asked for, no droop
};

/// Tilt and thrust that produce the world acceleration a_W (ENU) at the current heading, with the yaw
/// rate passed through. +pitch accelerates along the heading, +roll to its right.
vehicle::Command accelerationCommand(const vehicle::VehicleModel& model, const vehicle::VehicleState& state,
                                     const Eigen::Vector3d& a_W, double yaw_rate_radps, double max_tilt_rad,
                                     double max_accel_up_mps2);

/// The velocity loop: the command that drives v_WB_W toward v_ref_W.
vehicle::Command velocityCommand(const vehicle::VehicleModel& model, const vehicle::VehicleState& state,
                                 const Eigen::Vector3d& v_ref_W, double yaw_rate_radps,
                                 const VelocityLoop& loop);

/// The heading (yaw of R_WB) of a state, rad.
double headingOf(const vehicle::VehicleState& state);

/// Yaw rate turning the heading toward the horizontal direction of v_W (holds it under 0.3 m/s).
double yawRateToward(const vehicle::VehicleState& state, const Eigen::Vector3d& v_W, double k_heading_per_s,
                     double max_yaw_rate_radps);

}  // namespace pav::input

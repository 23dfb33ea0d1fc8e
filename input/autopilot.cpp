#include "input/autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "input/cruise_pilot.hpp"

namespace pav::input {
namespace {

void validateLoop(const VelocityLoop& l) {
  core::checkField(std::isfinite(l.k_velocity_per_s) && l.k_velocity_per_s > 0, "k_velocity",
                   l.k_velocity_per_s, "must be > 0");
  core::checkField(std::isfinite(l.k_vertical_per_s) && l.k_vertical_per_s > 0, "k_vertical",
                   l.k_vertical_per_s, "must be > 0");
  core::checkField(std::isfinite(l.max_tilt_rad) && l.max_tilt_rad > 0 && l.max_tilt_rad < 1.5, "max_tilt",
                   l.max_tilt_rad, "must be in (0, 1.5) rad");
  core::checkField(std::isfinite(l.max_accel_up_mps2) && l.max_accel_up_mps2 > 0, "max_accel_up",
                   l.max_accel_up_mps2, "must be > 0 m/s^2");
}

}  // namespace

void validate(const AutopilotParams& p) {
  if (p.waypoints_W.empty()) core::rejectField("waypoints", "[]", "needs at least one waypoint");
  for (std::size_t i = 0; i < p.waypoints_W.size(); ++i) {
    core::checkField(p.waypoints_W[i].allFinite(), "waypoints[" + std::to_string(i) + "]",
                     p.waypoints_W[i].norm(), "must be finite");
  }
  if (p.mode == PathMode::kAirway && p.waypoints_W.size() < 2) {
    throw std::invalid_argument("waypoints: an airway needs at least two points");
  }
  core::checkField(std::isfinite(p.speed_mps) && p.speed_mps > 0, "speed", p.speed_mps, "must be > 0 m/s");
  core::checkField(std::isfinite(p.acceptance_radius_m) && p.acceptance_radius_m > 0, "acceptance_radius",
                   p.acceptance_radius_m, "must be > 0 m");
  core::checkField(std::isfinite(p.k_position_per_s) && p.k_position_per_s > 0, "k_position",
                   p.k_position_per_s, "must be > 0");
  core::checkField(std::isfinite(p.k_heading_per_s) && p.k_heading_per_s >= 0, "k_heading", p.k_heading_per_s,
                   "must be >= 0");
  validateLoop(p.loop);
}

Autopilot::Autopilot(AutopilotParams params, const vehicle::VehicleModel& model)
    : params_(std::move(params)), model_(model) {
  validate(params_);
  if (params_.mode == PathMode::kAirway) leg_ = 1;
}

Eigen::Vector3d Autopilot::velocitySetpoint(const vehicle::VehicleState& s) {
  const auto& wp = params_.waypoints_W;
  const std::size_t last = wp.size() - 1;
  const double v_max = params_.speed_mps;
  if (params_.mode == PathMode::kWaypoints) {
    while (leg_ < last && (wp[leg_] - s.p_WB).norm() < params_.acceptance_radius_m) ++leg_;
    const Eigen::Vector3d d = wp[leg_] - s.p_WB;
    const double dist = d.norm();
    if (dist < 1e-9) return Eigen::Vector3d::Zero();
    // Intermediate waypoints are flown through at speed; the last one is approached and held.
    const double speed = leg_ == last ? std::min(v_max, params_.k_position_per_s * dist) : v_max;
    return speed * d / dist;
  }
  // Airway: project onto the current segment; move on once past its end.
  for (;;) {
    const Eigen::Vector3d a = wp[leg_ - 1], b = wp[leg_];
    const Eigen::Vector3d ab = b - a;
    const double len = ab.norm();
    const double along = len > 0 ? (s.p_WB - a).dot(ab) / len : 0.0;
    if (leg_ < last && (along >= len || (b - s.p_WB).norm() < params_.acceptance_radius_m)) {
      ++leg_;
      continue;
    }
    const Eigen::Vector3d tangent = len > 0 ? Eigen::Vector3d(ab / len) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d closest = a + std::clamp(along, 0.0, len) * tangent;
    const Eigen::Vector3d cross = closest - s.p_WB;
    // Along-track: cruise, slowing into the end of the last segment; cross-track: back to the centreline.
    const double remaining = len - along;
    const double v_along =
        leg_ == last ? std::clamp(params_.k_position_per_s * remaining, -v_max, v_max) : v_max;
    Eigen::Vector3d v = v_along * tangent + params_.k_position_per_s * cross;
    if (v.norm() > v_max) v *= v_max / v.norm();
    return v;
  }
}

PilotSample Autopilot::sample(std::int64_t, double, const vehicle::VehicleState& state) {
  const Eigen::Vector3d v_ref = velocitySetpoint(state);
  const double yaw_rate = params_.face_track ? yawRateToward(state, v_ref, params_.k_heading_per_s,
                                                             model_.limits.max_yaw_rate_radps)
                                             : 0.0;
  PilotSample out;
  out.command = velocityCommand(model_, state, v_ref, yaw_rate, params_.loop);
  out.raw = normalised(out.command, model_.limits);
  return out;
}

void validate(const CarelessParams& p) {
  core::checkField(p.target_W.allFinite(), "target", p.target_W.norm(), "must be finite");
  core::checkField(std::isfinite(p.speed_mps) && p.speed_mps > 0, "speed", p.speed_mps, "must be > 0 m/s");
  core::checkField(std::isfinite(p.max_tilt_rad) && p.max_tilt_rad > 0 && p.max_tilt_rad < 1.5, "max_tilt",
                   p.max_tilt_rad, "must be in (0, 1.5) rad");
}

CarelessPilot::CarelessPilot(const CarelessParams& params, const vehicle::VehicleModel& model)
    : params_(params), model_(model) {
  validate(params_);
}

PilotSample CarelessPilot::sample(std::int64_t, double, const vehicle::VehicleState& s) {
  Eigen::Vector3d d = params_.target_W - s.p_WB;
  d.z() = 0.0;  // straight at it in plan; the height is held at the target's
  // Past the target (or over it) it keeps the last direction: it does not turn back, it does not brake.
  if (!passed_) {
    if (d.norm() < 0.5 || (aimed_ && d.dot(direction_W_) <= 0.0)) {
      passed_ = true;
    } else {
      direction_W_ = d.normalized();
      aimed_ = true;
    }
  }
  VelocityLoop loop;
  loop.max_tilt_rad = params_.max_tilt_rad;
  loop.k_velocity_per_s = 2.0;
  Eigen::Vector3d v_ref = params_.speed_mps * direction_W_;
  v_ref.z() = std::clamp(1.0 * (params_.target_W.z() - s.p_WB.z()), -1.5, 1.5);
  PilotSample out;
  out.command =
      velocityCommand(model_, s, v_ref, yawRateToward(s, v_ref, 1.0, model_.limits.max_yaw_rate_radps), loop);
  out.raw = normalised(out.command, model_.limits);
  return out;
}

}  // namespace pav::input

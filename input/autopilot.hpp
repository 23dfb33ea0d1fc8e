// Scripted pilots that fly a path: an autopilot over waypoints or along an
// airway centreline, and a careless pilot that flies straight at a target.
// Outer loop on position and velocity (input/guidance.hpp); the inner loop is
// the vehicle's own attitude control. Neither knows about obstacles.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "input/guidance.hpp"
#include "input/pilot.hpp"

namespace pav::input {

enum class PathMode {
  kWaypoints,  // head straight for each waypoint in turn, switching within the acceptance radius
  kAirway,     // follow the polyline through the waypoints: along-track speed plus cross-track correction
};

struct AutopilotParams {
  PathMode mode = PathMode::kWaypoints;
  std::vector<Eigen::Vector3d> waypoints_W;  // at least one; world ENU
  double speed_mps = 2.0;                    // cruise speed along the path
  double acceptance_radius_m = 0.5;          // a waypoint counts as reached this close
  double k_position_per_s = 0.8;             // position (cross-track, arrival) error → velocity
  double k_heading_per_s = 1.0;              // turns the nose toward the direction of flight
  bool face_track = true;                    // false: keep the initial heading
  VelocityLoop loop;
  // "waypoints": "route" in a script: the scenario's airspace route (or its gates) is flown; the pilot
  // factory fills waypoints_W from the scenario (trainer/session/pilots.cpp).
  bool route_from_scenario = false;
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const AutopilotParams& params);

/// The autopilot. It remembers which waypoint or segment it is on (the only state).
class Autopilot : public Pilot {
 public:
  Autopilot(AutopilotParams params, const vehicle::VehicleModel& model);
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override { return {"autopilot", "", "", ""}; }
  /// The velocity the outer loop asks for in this state (advances the leg like sample()).
  Eigen::Vector3d velocitySetpoint(const vehicle::VehicleState& state);
  /// Index of the waypoint being flown to (mode kWaypoints) or the end of the segment (kAirway).
  std::size_t leg() const { return leg_; }

 private:
  AutopilotParams params_;
  vehicle::VehicleModel model_;
  std::size_t leg_ = 0;
};

struct CarelessParams {
  Eigen::Vector3d target_W = Eigen::Vector3d(20.0, 0.0, 1.5);
  double speed_mps = 3.0;
  double max_tilt_rad = 0.5;  // pushes harder than a careful pilot
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const CarelessParams& params);

/// Flies straight at the target (in plan, holding the target's height) at full speed, never slowing and never
/// looking at obstacles; once past it keeps going the same way. The case the assist exists to rescue.
class CarelessPilot : public Pilot {
 public:
  CarelessPilot(const CarelessParams& params, const vehicle::VehicleModel& model);
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override { return {"careless", "", "", ""}; }

 private:
  CarelessParams params_;
  vehicle::VehicleModel model_;
  Eigen::Vector3d direction_W_ = Eigen::Vector3d::UnitX();
  bool aimed_ = false, passed_ = false;
};

}  // namespace pav::input

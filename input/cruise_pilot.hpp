// A scripted pilot that holds a constant-velocity approach: the paper's
// head-on case. It flies like a pilot watching the instruments: outer loops
// on velocity and position, its own tilt limit, and no knowledge of
// obstacles (the avoidance must do that part).
#pragma once

#include <Eigen/Core>

#include "input/pilot.hpp"
#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::input {

struct CruisePilotParams {
  double speed_mps = 2.0;                                // forward, along the heading it holds (0 = world +x)
  double altitude_m = 1.5;                               // held with thrust
  double lateral_y_m = 0.0;                              // held with roll
  double max_tilt_rad = 0.35;                            // the pilot's own stick limit (20 deg)
  double k_speed_per_s = 1.0;                            // a_x = k (v_ref - v_x)
  double k_lateral_per_s2 = 1.0, k_lateral_per_s = 1.8;  // a_y = kp (y_ref - y) - kd v_y
  double k_altitude_per_s2 = 2.0, k_altitude_per_s = 2.8;  // a_z = kp (z_ref - z) - kd v_z
  double k_heading_per_s = 1.0;                            // yaw rate = k (0 - yaw)
};

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const CruisePilotParams& params);

/// The pilot's command for the current state (no memory: same state, same command).
vehicle::Command cruisePilot(const CruisePilotParams& params, const vehicle::VehicleModel& model,
                             const vehicle::VehicleState& state);

/// Level off, brake to a stop and hold height and track (those of hold_W): what the trainer flies while the
/// pilot's input is lost.
vehicle::Command holdHover(const vehicle::VehicleModel& model, const vehicle::VehicleState& state,
                           const Eigen::Vector3d& hold_W);

/// The cruise pilot as a Pilot source.
class CruisePilot : public Pilot {
 public:
  CruisePilot(const CruisePilotParams& params, const vehicle::VehicleModel& model)
      : params_(params), model_(model) {}
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override { return {"cruise", "", "", ""}; }

 private:
  CruisePilotParams params_;
  vehicle::VehicleModel model_;
};

/// A command normalised by the vehicle's limits: the "raw stick" of a scripted pilot, in [-1, 1].
std::array<double, 4> normalised(const vehicle::Command& c, const vehicle::CommandLimits& limits);

}  // namespace pav::input

// A timeline pilot: keyframes (time → attitude/thrust or velocity setpoints)
// with interpolation, as read from assets/pilots/*.json.
#pragma once

#include <array>
#include <vector>

#include "input/guidance.hpp"
#include "input/pilot.hpp"

namespace pav::input {

enum class Interpolation {
  kStep,    // hold each keyframe until the next
  kLinear,  // straight lines between keyframes
  kSmooth,  // smoothstep between keyframes: C1, zero slope at each keyframe, never overshoots
};

enum class SetpointKind {
  kAttitude,  // values: roll [rad], pitch [rad], yaw rate [rad/s], thrust [N]
  kVelocity,  // values: forward, left, up [m/s] in the heading frame, yaw rate [rad/s]
};

struct Keyframe {
  double t_s = 0.0;
  std::array<double, 4> values{0.0, 0.0, 0.0, 0.0};
};

struct TimelineParams {
  SetpointKind kind = SetpointKind::kAttitude;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<Keyframe> keyframes;  // strictly increasing t_s, at least one
  VelocityLoop loop;                // velocity setpoints only
};

/// Throws std::invalid_argument naming the field and value if the timeline is unusable.
void validate(const TimelineParams& params);

/// The setpoint at time t: the first keyframe's before it, the last one's after it.
std::array<double, 4> interpolate(const TimelineParams& params, double t_s);

class TimelinePilot : public Pilot {
 public:
  TimelinePilot(TimelineParams params, const vehicle::VehicleModel& model);
  PilotSample sample(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  PilotInfo info() const override { return {"timeline", "", "", ""}; }

 private:
  TimelineParams params_;
  vehicle::VehicleModel model_;
};

}  // namespace pav::input

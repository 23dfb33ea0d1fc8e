#include "input/timeline_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "input/cruise_pilot.hpp"

namespace pav::input {

void validate(const TimelineParams& p) {
  using core::rejectField;
  if (p.keyframes.empty()) rejectField("keyframes", "[]", "needs at least one keyframe");
  for (std::size_t i = 0; i < p.keyframes.size(); ++i) {
    const auto& k = p.keyframes[i];
    const std::string at = "keyframes[" + std::to_string(i) + "]";
    if (!std::isfinite(k.t_s) || k.t_s < 0.0) rejectField(at + ".t", k.t_s, "must be a time >= 0 [s]");
    if (i > 0 && !(k.t_s > p.keyframes[i - 1].t_s))
      rejectField(at + ".t", k.t_s, "must be later than the keyframe before");
    for (double v : k.values) {
      if (!std::isfinite(v)) rejectField(at, v, "values must be finite");
    }
    if (p.kind == SetpointKind::kAttitude && k.values[3] < 0.0)
      rejectField(at + ".thrust", k.values[3], "must be >= 0 [N]");
  }
}

std::array<double, 4> interpolate(const TimelineParams& p, double t) {
  const auto& ks = p.keyframes;
  if (t <= ks.front().t_s) return ks.front().values;
  if (t >= ks.back().t_s) return ks.back().values;
  // The first keyframe later than t; the one before it starts the segment.
  const auto next =
      std::upper_bound(ks.begin(), ks.end(), t, [](double x, const Keyframe& k) { return x < k.t_s; });
  const Keyframe& b = *next;
  const Keyframe& a = *(next - 1);
  double u = (t - a.t_s) / (b.t_s - a.t_s);
  switch (p.interpolation) {
    case Interpolation::kStep:
      return a.values;
    case Interpolation::kSmooth:
      u = u * u * (3.0 - 2.0 * u);
      break;
    case Interpolation::kLinear:
      break;
  }
  std::array<double, 4> out{};
  for (std::size_t i = 0; i < 4; ++i) out[i] = a.values[i] + u * (b.values[i] - a.values[i]);
  return out;
}

TimelinePilot::TimelinePilot(TimelineParams params, const vehicle::VehicleModel& model)
    : params_(std::move(params)), model_(model) {
  validate(params_);
}

PilotSample TimelinePilot::sample(std::int64_t, double t_s, const vehicle::VehicleState& state) {
  const auto v = interpolate(params_, t_s);
  PilotSample s;
  if (params_.kind == SetpointKind::kAttitude) {
    s.command = {v[0], v[1], v[2], v[3]};
  } else {
    const double yaw = headingOf(state), c = std::cos(yaw), sn = std::sin(yaw);
    const Eigen::Vector3d v_ref_W(c * v[0] - sn * v[1], sn * v[0] + c * v[1], v[2]);
    s.command = velocityCommand(model_, state, v_ref_W, v[3], params_.loop);
  }
  s.raw = normalised(s.command, model_.limits);
  return s;
}

}  // namespace pav::input

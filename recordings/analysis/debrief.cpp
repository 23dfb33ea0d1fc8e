#include "recordings/analysis/debrief.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "recordings/session/extra_fields.hpp"

namespace pav::recordings {

std::optional<double> frameExtra(const Frame& f, const char* name) {
  for (const auto& e : f.extra)
    if (e.name == name) return e.value;
  return std::nullopt;
}

void DebriefAccumulator::frame(const Frame& f) {
  if (any_) {
    const double dt = f.t_s - last_t_;
    if (last_in_field_) in_field_ += dt;  // each frame holds until the next (metrics' frameDt)
    last_dt_ = dt;
    if (f.p_WB.allFinite() && last_p_.allFinite()) {
      const double step = (f.p_WB - last_p_).norm();
      distance_ += step;
      if (step > 0.0 && f.p_WB == start_W_) to_start_.emplace_back(f.tick, step);
    }
  }
  if (f.v_WB_W.allFinite()) max_speed_ = std::max(max_speed_, f.v_WB_W.norm());
  if (const auto sep = frameExtra(f, airspace_fields::kTrafficSeparation); sep && std::isfinite(*sep))
    closest_traffic_ = std::min(closest_traffic_.value_or(*sep), *sep);
  any_ = true;
  last_in_field_ = f.n_in_soi > 0;
  last_t_ = f.t_s;
  last_p_ = f.p_WB;
}

void DebriefAccumulator::event(const Event& e) {
  if (e.type == events::kVehicleReset) resets_.push_back(e.tick);
}

Debrief DebriefAccumulator::finish(const Summary& s) const {
  Debrief d;
  d.max_speed_mps = max_speed_;
  d.max_altitude_m = s.max_altitude_m;
  d.distance_m = distance_;
  for (const auto& [tick, step] : to_start_)
    if (std::find(resets_.begin(), resets_.end(), tick) != resets_.end()) d.distance_m -= step;
  d.flight_time_s = s.duration_s;
  d.time_in_field_s = in_field_ + (last_in_field_ ? last_dt_ : 0.0);  // the last frame holds its dt
  d.assist_authority_share = s.metrics.assist_share;
  d.closest_approach_m = s.min_clearance_m;
  d.closest_traffic_m = closest_traffic_;
  return d;
}

}  // namespace pav::recordings

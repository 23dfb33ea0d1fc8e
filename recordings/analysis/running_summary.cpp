#include "recordings/analysis/running_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pav::recordings {

void RunningSummary::Reversals::step(double x, double threshold) {
  if (direction == 0) {
    if (std::abs(x - extreme) > threshold) direction = x > extreme ? 1 : -1, extreme = x;
  } else if ((x - extreme) * direction > 0) {
    extreme = x;  // still moving the same way
  } else if (std::abs(x - extreme) > threshold) {
    ++count;  // turned back by more than the threshold
    direction = -direction;
    extreme = x;
  }
}

void RunningSummary::Minima::step(double c, double h) {
  if (!extreme) extreme = c;
  if (falling) {
    if (c < *extreme)
      extreme = c;
    else if (c > *extreme + h)
      ++count, falling = false, extreme = c;
  } else {
    if (c > *extreme)
      extreme = c;
    else if (c < *extreme - h)
      falling = true, extreme = c;
  }
}

void RunningSummary::SignChanges::step(double v, double eps) {
  const int sign = v > eps ? 1 : (v < -eps ? -1 : 0);
  if (sign != 0 && last != 0 && sign != last) ++count;
  if (sign != 0) last = sign;
}

RunningSummary::RunningSummary(const Scenario& sc, const MetricsOptions& o)
    : scenario_(sc), options_(o), tilt_(sc.vehicle.limits.max_tilt_rad), debrief_(sc.initial_position_W) {
  // Past them all is past the farthest: one test per frame, not one per obstacle (a city has 10 000).
  const double hull = sc.vehicle.arm_radius_m;
  last_x_ = -std::numeric_limits<double>::infinity();
  for (const auto& b : sc.obstacles) last_x_ = std::max(last_x_, b.center_W.x() + 0.5 * b.size_m.x() + hull);
  by_x_.resize(sc.obstacles.size());
  for (std::size_t k = 0; k < by_x_.size(); ++k) {
    by_x_[k] = k;
    max_half_x_ = std::max(max_half_x_, 0.5 * sc.obstacles[k].size_m.x());
  }
  std::sort(by_x_.begin(), by_x_.end(), [&](std::size_t a, std::size_t b) {
    return sc.obstacles[a].center_W.x() < sc.obstacles[b].center_W.x();
  });
}

void RunningSummary::weigh(Sums& s, const Pending& f, double dt, const MetricsOptions& o) {
  s.total_t += dt;
  s.sum_r2 += f.raw_roll * f.raw_roll * dt;
  s.sum_p2 += f.raw_pitch * f.raw_pitch * dt;
  s.assist += f.assist * dt;
  s.pilot += f.pilot * dt;
  if (f.clearance_m && *f.clearance_m < o.clearance_threshold_m) s.below_clearance_s += dt;
}

void RunningSummary::event(const Event& e) {
  debrief_.event(e);
  collisions_ += e.type == events::kCollision;
  ground_contacts_ += e.type == events::kGroundContact;
  // Stand-off is the distance a vehicle kept: nothing after it first hit an obstacle counts.
  if (e.type == events::kCollision) first_collision_tick_ = std::min(first_collision_tick_, e.tick);
  if (e.type != events::kCollision && e.type != events::kGroundContact) return;
  any_impact_ = true;
  if (!e.impact) {
    impact_speed_unknown_ = true;  // recorded before impacts had a speed: assume the worst
    return;
  }
  max_impact_speed_ = std::max(max_impact_speed_.value_or(e.impact->speed_mps), e.impact->speed_mps);
}

void RunningSummary::frame(const Frame& f) {
  if (last_) {
    weigh(sums_, *last_, f.t_s - last_->t_s, options_);
    before_last_t_ = last_->t_s;
  }
  const double assist = std::abs(f.avoidance.roll_rad) + std::abs(f.avoidance.pitch_rad);
  assistAgreement(f, assist);
  clearanceFacts(f);
  signalReversals(f);
  taskFacts(f);
  footprintFacts(f);
  debrief_.frame(f);

  Pending p;
  p.t_s = f.t_s;
  p.raw_roll = f.pilot_raw[0];
  p.raw_pitch = f.pilot_raw[1];
  p.assist = assist;
  p.pilot = std::abs(f.pilot.roll_rad) + std::abs(f.pilot.pitch_rad);
  p.clearance_m = f.clearance_m;
  p.p_WB = f.p_WB;
  p.in_contact = f.in_contact;
  last_ = p;
  ++n_;
}

void RunningSummary::assistAgreement(const Frame& f, double assist) {
  if (!(assist > 0.0)) return;
  ++assisted_;
  // Opposed: on a channel where both act beyond 1 % of the tilt range, with opposite signs.
  const auto opposes = [&](double p, double q) {
    return std::abs(p) > 0.01 * tilt_ && std::abs(q) > 0.01 * tilt_ && p * q < 0;
  };
  opposed_ +=
      opposes(f.pilot.roll_rad, f.avoidance.roll_rad) || opposes(f.pilot.pitch_rad, f.avoidance.pitch_rad);
}

void RunningSummary::clearanceFacts(const Frame& f) {
  if (!f.clearance_m) return;
  const double c = *f.clearance_m;
  min_separation_ = std::min(min_separation_.value_or(c), c);
  // Against a surface the clearance is 0 by construction, not a time to collision.
  if (last_ && last_->clearance_m && c > 0.0 && !f.in_contact) {
    const double closing = (*last_->clearance_m - c) / (f.t_s - last_->t_s);
    if (closing > 0.0 && f.t_s > last_->t_s) {
      const double ttc = c / closing;
      min_ttc_ = std::min(min_ttc_.value_or(ttc), ttc);
    }
  }
  if (f.n_in_soi > 0 && !f.in_contact && f.v_WB_W.head<2>().norm() <= options_.stopped_speed_mps)
    held_.emplace_back(f.tick, c);  // horizontally still
}

void RunningSummary::signalReversals(const Frame& f) {
  const MetricsOptions& o = options_;
  if (n_ == 0) roll_.extreme = f.pilot_raw[0], pitch_.extreme = f.pilot_raw[1];
  roll_.step(f.pilot_raw[0], o.reversal_threshold);
  pitch_.step(f.pilot_raw[1], o.reversal_threshold);
  if (f.clearance_m && f.n_in_soi != 0) minima_.step(*f.clearance_m, o.bounce_hysteresis_m);
  force_x_.step(f.F_rep_B.x(), o.force_epsilon);
  force_y_.step(f.F_rep_B.y(), o.force_epsilon);
}

void RunningSummary::taskFacts(const Frame& f) {
  if (!scenario_.obstacles.empty() && !completion_t_ && f.p_WB.x() > last_x_) completion_t_ = f.t_s;
  if (f.closest_point_m)
    min_closest_ = std::min(min_closest_.value_or(*f.closest_point_m), *f.closest_point_m);
  max_altitude_ = std::max(max_altitude_, f.p_WB.z());
  // The slowest point of the approach while points were in the SOI.
  if (f.n_in_soi > 0 && (!stop_ || f.v_WB_W.x() < stop_->speed_mps)) {
    stop_ = StopPoint{f.t_s,
                      f.v_WB_W.x(),
                      f.v_WB_W.x() <= options_.stopped_speed_mps && !f.in_contact,
                      f.in_contact,
                      f.p_WB,
                      f.clearance_m.value_or(0.0),
                      f.closest_point_m.value_or(0.0)};
  }
}

void RunningSummary::footprintFacts(const Frame& f) {
  // climbed_over needs every frame against the obstacles under it; the summary asks only when the session
  // passed them without a collision, known at the end, so both facts are kept for every frame. Only the
  // obstacles whose x range can hold the vehicle are tested (the same test, on fewer boxes: a city has
  // 10 000), and nothing once the answer is no.
  if ((over_footprint_ && below_top_) || by_x_.empty()) return;
  const double hull = scenario_.vehicle.arm_radius_m;
  const double reach = max_half_x_ * (1.0 + 1e-9) + 1e-9;  // wider than any box: the exact test decides
  const auto& obs = scenario_.obstacles;
  auto it = std::lower_bound(by_x_.begin(), by_x_.end(), f.p_WB.x() - reach,
                             [&](std::size_t k, double x) { return obs[k].center_W.x() < x; });
  for (; it != by_x_.end() && obs[*it].center_W.x() <= f.p_WB.x() + reach; ++it) {
    const ObstacleSpec& b = obs[*it];
    const Eigen::Vector3d d = (f.p_WB - b.center_W).cwiseAbs() - 0.5 * b.size_m;
    if (d.x() < 0.0 && d.y() < 0.0) {  // over (or in) the footprint
      over_footprint_ = true;
      below_top_ = below_top_ || f.p_WB.z() - hull < b.center_W.z() + 0.5 * b.size_m.z();
    }
  }
}

Metrics RunningSummary::metrics() const {
  Metrics m;
  m.collisions = collisions_;
  if (n_ == 0) return m;
  Sums sums = sums_;
  weigh(sums, *last_, n_ > 1 ? last_->t_s - before_last_t_ : 0.0, options_);
  m.min_separation_m = min_separation_;
  m.min_ttc_s = min_ttc_;
  m.time_below_clearance_s = sums.below_clearance_s;
  if (sums.total_t > 0) {
    m.stick_rms_roll = std::sqrt(sums.sum_r2 / sums.total_t);
    m.stick_rms_pitch = std::sqrt(sums.sum_p2 / sums.total_t);
    m.stick_reversal_rate_hz = (roll_.count + pitch_.count) / sums.total_t;
  }
  m.assist_share = sums.assist + sums.pilot > 0 ? sums.assist / (sums.assist + sums.pilot) : 0.0;
  if (assisted_ > 0) m.disagreement = static_cast<double>(opposed_) / assisted_;  // no assist: undefined
  m.bounces = std::max(minima_.count - 1, 0);  // the first approach is no bounce
  m.force_sign_reversals = force_x_.count + force_y_.count;
  std::vector<double> held;
  for (const auto& [tick, c] : held_)
    if (tick < first_collision_tick_) held.push_back(c);
  if (!held.empty()) {
    std::nth_element(held.begin(), held.begin() + static_cast<std::ptrdiff_t>(held.size() / 2), held.end());
    m.standoff_m = held[held.size() / 2];
  }
  m.completion_time_s = completion_t_;
  return m;
}

void RunningSummary::impacts(Summary& s) const {
  s.collisions = s.metrics.collisions;
  s.ground_contacts = ground_contacts_;
  s.max_impact_speed_mps = max_impact_speed_;
  if (any_impact_) {
    const bool hard =
        impact_speed_unknown_ || (max_impact_speed_ && *max_impact_speed_ > options_.contact_max_speed_mps);
    s.outcome = hard ? kOutcomeCrash : kOutcomeContact;
  }
}

void RunningSummary::obstaclesPassed(Summary& s) const {
  const double hull = scenario_.vehicle.arm_radius_m;
  s.passed_obstacles =
      !scenario_.obstacles.empty() && s.metrics.completion_time_s.has_value() &&
      std::all_of(scenario_.obstacles.begin(), scenario_.obstacles.end(), [&](const ObstacleSpec& b) {
        return s.final_position_W.x() > b.center_W.x() + 0.5 * b.size_m.x() + hull;
      });
  if (s.passed_obstacles && s.collisions == 0) s.climbed_over = over_footprint_ && !below_top_;
}

Summary RunningSummary::summary(const std::string& status) const {
  Summary s;
  s.status = status;
  s.metrics = metrics();
  impacts(s);
  s.min_clearance_m = s.metrics.min_separation_m;
  s.in_contact_at_end = n_ > 0 && last_->in_contact;
  s.min_closest_point_m = min_closest_;
  s.max_altitude_m = max_altitude_;
  s.stop = stop_;
  if (n_ > 0) {
    s.duration_s = last_->t_s;
    s.final_position_W = last_->p_WB;
  }
  obstaclesPassed(s);
  s.debrief = debrief_.finish(s);
  return s;
}

}  // namespace pav::recordings

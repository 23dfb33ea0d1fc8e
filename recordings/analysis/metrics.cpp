#include "recordings/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "recordings/analysis/debrief.hpp"

namespace pav::recordings {
namespace {

double frameDt(std::span<const Frame> frames, std::size_t i) {
  return i + 1 < frames.size() ? frames[i + 1].t_s - frames[i].t_s
                               : (i > 0 ? frames[i].t_s - frames[i - 1].t_s : 0.0);
}

// Direction changes of a signal that count only after the signal has moved
// at least `threshold` since the last extreme (ignores tremor and noise).
int reversals(std::span<const Frame> frames, int axis, double threshold) {
  if (frames.empty()) return 0;
  const auto k = static_cast<std::size_t>(axis);
  int count = 0, direction = 0;             // +1 rising, -1 falling, 0 not yet moved
  double extreme = frames[0].pilot_raw[k];  // the start, then the latest peak or trough
  for (const auto& f : frames) {
    const double x = f.pilot_raw[k];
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
  return count;
}

// Local minima of clearance inside the SOI, each confirmed by a recovery of at least h (hysteresis).
int clearanceMinima(std::span<const Frame> frames, double h) {
  int minima = 0;
  bool falling = true;
  std::optional<double> extreme;  // the running minimum while falling, maximum while rising
  for (const auto& f : frames) {
    if (!f.clearance_m || f.n_in_soi == 0) continue;
    const double c = *f.clearance_m;
    if (!extreme) extreme = c;
    if (falling) {
      if (c < *extreme)
        extreme = c;
      else if (c > *extreme + h)
        ++minima, falling = false, extreme = c;
    } else {
      if (c > *extreme)
        extreme = c;
      else if (c < *extreme - h)
        falling = true, extreme = c;
    }
  }
  return minima;
}

int signReversals(std::span<const Frame> frames, int axis, double eps) {
  int count = 0, last = 0;
  for (const auto& f : frames) {
    const double v = f.F_rep_B[axis];
    const int sign = v > eps ? 1 : (v < -eps ? -1 : 0);
    if (sign != 0 && last != 0 && sign != last) ++count;
    if (sign != 0) last = sign;
  }
  return count;
}

}  // namespace

Metrics computeMetrics(const Scenario& sc, std::span<const Frame> frames, std::span<const Event> events,
                       const MetricsOptions& o) {
  Metrics m;
  // Stand-off is the distance a vehicle kept: nothing after it first hit an obstacle counts.
  std::int64_t first_collision_tick = std::numeric_limits<std::int64_t>::max();
  for (const auto& e : events) {
    if (e.type != events::kCollision) continue;
    ++m.collisions;
    first_collision_tick = std::min(first_collision_tick, e.tick);
  }
  if (frames.empty()) return m;

  double sum_r2 = 0, sum_p2 = 0, assist = 0, pilot = 0, total_t = 0;
  int assisted = 0, opposed = 0;
  std::vector<double> held;
  const double tilt = sc.vehicle.limits.max_tilt_rad;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const double dt = frameDt(frames, i);
    total_t += dt;
    sum_r2 += f.pilot_raw[0] * f.pilot_raw[0] * dt;
    sum_p2 += f.pilot_raw[1] * f.pilot_raw[1] * dt;
    const double a = std::abs(f.avoidance.roll_rad) + std::abs(f.avoidance.pitch_rad);
    assist += a * dt;
    pilot += (std::abs(f.pilot.roll_rad) + std::abs(f.pilot.pitch_rad)) * dt;
    if (a > 0.0) {
      ++assisted;
      // Opposed: on a channel where both act beyond 1 % of the tilt range, with opposite signs.
      const auto opposes = [&](double p, double q) {
        return std::abs(p) > 0.01 * tilt && std::abs(q) > 0.01 * tilt && p * q < 0;
      };
      opposed += opposes(f.pilot.roll_rad, f.avoidance.roll_rad) ||
                 opposes(f.pilot.pitch_rad, f.avoidance.pitch_rad);
    }
    if (f.clearance_m) {
      const double c = *f.clearance_m;
      m.min_separation_m = std::min(m.min_separation_m.value_or(c), c);
      if (c < o.clearance_threshold_m) m.time_below_clearance_s += dt;
      // Against a surface the clearance is 0 by construction, not a time to collision.
      if (i > 0 && frames[i - 1].clearance_m && c > 0.0 && !f.in_contact) {
        const double closing = (*frames[i - 1].clearance_m - c) / (f.t_s - frames[i - 1].t_s);
        if (closing > 0.0 && f.t_s > frames[i - 1].t_s) {
          const double ttc = c / closing;
          m.min_ttc_s = std::min(m.min_ttc_s.value_or(ttc), ttc);
        }
      }
      if (f.n_in_soi > 0 && !f.in_contact && f.tick < first_collision_tick) {
        if (f.v_WB_W.head<2>().norm() <= o.stopped_speed_mps) held.push_back(c);  // horizontally still
      }
    }
  }
  if (total_t > 0) {
    m.stick_rms_roll = std::sqrt(sum_r2 / total_t);
    m.stick_rms_pitch = std::sqrt(sum_p2 / total_t);
    m.stick_reversal_rate_hz =
        (reversals(frames, 0, o.reversal_threshold) + reversals(frames, 1, o.reversal_threshold)) / total_t;
  }
  m.assist_share = assist + pilot > 0 ? assist / (assist + pilot) : 0.0;
  if (assisted > 0) m.disagreement = static_cast<double>(opposed) / assisted;  // no assist: undefined
  m.bounces =
      std::max(clearanceMinima(frames, o.bounce_hysteresis_m) - 1, 0);  // the first approach is no bounce
  m.force_sign_reversals =
      signReversals(frames, 0, o.force_epsilon) + signReversals(frames, 1, o.force_epsilon);
  if (!held.empty()) {
    std::nth_element(held.begin(), held.begin() + static_cast<std::ptrdiff_t>(held.size() / 2), held.end());
    m.standoff_m = held[held.size() / 2];
  }
  if (!sc.obstacles.empty()) {
    // Past them all is past the farthest: one pass over the obstacles, not one per frame (a city has 10 000).
    const double hull = sc.vehicle.arm_radius_m;
    double last_x = -std::numeric_limits<double>::infinity();
    for (const auto& b : sc.obstacles) last_x = std::max(last_x, b.center_W.x() + 0.5 * b.size_m.x() + hull);
    for (const auto& f : frames) {
      if (f.p_WB.x() > last_x) {
        m.completion_time_s = f.t_s;
        break;
      }
    }
  }
  return m;
}

Summary summarize(const Scenario& sc, std::span<const Frame> frames, std::span<const Event> events,
                  const std::string& status, const MetricsOptions& o) {
  Summary s;
  s.status = status;
  s.metrics = computeMetrics(sc, frames, events, o);
  s.collisions = s.metrics.collisions;
  for (const auto& e : events) s.ground_contacts += e.type == events::kGroundContact;
  s.min_clearance_m = s.metrics.min_separation_m;
  bool speed_unknown = false;
  bool any_impact = false;
  for (const auto& e : events) {
    if (e.type != events::kCollision && e.type != events::kGroundContact) continue;
    any_impact = true;
    if (!e.impact) {
      speed_unknown = true;  // recorded before impacts had a speed: assume the worst
      continue;
    }
    s.max_impact_speed_mps =
        std::max(s.max_impact_speed_mps.value_or(e.impact->speed_mps), e.impact->speed_mps);
  }
  if (any_impact) {
    const bool hard =
        speed_unknown || (s.max_impact_speed_mps && *s.max_impact_speed_mps > o.contact_max_speed_mps);
    s.outcome = hard ? kOutcomeCrash : kOutcomeContact;
  }
  s.in_contact_at_end = !frames.empty() && frames.back().in_contact;
  const double hull = sc.vehicle.arm_radius_m;
  for (const auto& f : frames) {
    if (f.closest_point_m) {
      s.min_closest_point_m =
          std::min(s.min_closest_point_m.value_or(*f.closest_point_m), *f.closest_point_m);
    }
    s.max_altitude_m = std::max(s.max_altitude_m, f.p_WB.z());
    // The slowest point of the approach while points were in the SOI.
    if (f.n_in_soi > 0 && (!s.stop || f.v_WB_W.x() < s.stop->speed_mps)) {
      s.stop = StopPoint{f.t_s,
                         f.v_WB_W.x(),
                         f.v_WB_W.x() <= o.stopped_speed_mps && !f.in_contact,
                         f.in_contact,
                         f.p_WB,
                         f.clearance_m.value_or(0.0),
                         f.closest_point_m.value_or(0.0)};
    }
  }
  if (!frames.empty()) {
    s.duration_s = frames.back().t_s;
    s.final_position_W = frames.back().p_WB;
  }
  DebriefAccumulator debrief;
  for (const auto& f : frames) debrief.frame(f);
  s.debrief = debrief.finish(s);
  s.passed_obstacles = !sc.obstacles.empty() && s.metrics.completion_time_s.has_value() &&
                       std::all_of(sc.obstacles.begin(), sc.obstacles.end(), [&](const ObstacleSpec& b) {
                         return s.final_position_W.x() > b.center_W.x() + 0.5 * b.size_m.x() + hull;
                       });
  if (s.passed_obstacles && s.collisions == 0) {
    // Frames against obstacles, so only when the answer can be yes.
    bool over_footprint = false, below_top = false;
    for (const auto& f : frames) {
      for (const auto& b : sc.obstacles) {
        const Eigen::Vector3d d = (f.p_WB - b.center_W).cwiseAbs() - 0.5 * b.size_m;
        if (d.x() < 0.0 && d.y() < 0.0) {  // over (or in) the footprint
          over_footprint = true;
          below_top = below_top || f.p_WB.z() - hull < b.center_W.z() + 0.5 * b.size_m.z();
        }
      }
    }
    s.climbed_over = over_footprint && !below_top;
  }
  return s;
}

}  // namespace pav::recordings

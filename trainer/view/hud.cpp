#include "trainer/view/hud.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pav::trainer {

ViewMode nextView(ViewMode mode) {
  switch (mode) {
    case ViewMode::kChase:
      return ViewMode::kFirstPerson;
    case ViewMode::kFirstPerson:
      return ViewMode::kTopDown;
    case ViewMode::kTopDown:
      return ViewMode::kChase;
  }
  return ViewMode::kChase;
}

const char* viewName(ViewMode mode) {
  switch (mode) {
    case ViewMode::kChase:
      return "chase";
    case ViewMode::kFirstPerson:
      return "first person";
    case ViewMode::kTopDown:
      return "top-down";
  }
  return "chase";
}

HudTracker::HudTracker(const recordings::Scenario& sc) : field_(sc.field) {
  state_.assist_on = sc.assist;
  state_.haptics_available = sc.haptics.law != haptics::Law::kOff;
}

void HudTracker::control(const TickData& d, const recordings::Frame& f) {
  state_.frame = f;
  sensed(d.reading, f);
  state_.pad_unplugged = !f.pilot_connected;
}

void HudTracker::sensed(const SensorReading& reading, const recordings::Frame& f) {
  state_.soi_B.clear();
  if (!reading.valid) return;
  constexpr std::size_t kMaxPoints = 4000;
  const Eigen::Vector3d v_WB_B = frameAttitude(f).transpose() * f.v_WB_W;
  const double a = field_.a_max_mps2 > 0 ? field_.a_max_mps2 : 1.0;
  const bool moving = reading.velocities_B.size() == reading.points_B.size();
  for (std::size_t i = 0; i < reading.points_B.size() && state_.soi_B.size() < kMaxPoints; ++i) {
    const Eigen::Vector3d p = reading.points_B[i].cast<double>();
    const Eigen::Vector3d v_P =
        moving ? Eigen::Vector3d(reading.velocities_B[i].cast<double>()) : Eigen::Vector3d::Zero();
    if (!p.allFinite() || !v_P.allFinite()) continue;
    // Nothing farther than r_soi plus the braking distance of the fastest approach can be in U: most of a
    // city's cloud is passed over without the point's field.
    const double v = v_WB_B.norm() + v_P.norm(), reach = field_.r_soi_m + v * v / (2.0 * a);
    if (p.squaredNorm() > reach * reach) continue;
    if (avoidance::pointField(field_, p, v_WB_B, v_P).in_set) state_.soi_B.push_back(p);
  }
}

void HudTracker::event(const recordings::Event& e) {
  namespace ev = recordings::events;
  const std::string& t = e.type;
  if (t == ev::kCollision || t == ev::kGroundContact) state_.collision_until_s = e.t_s + 2.0;
  if (t == ev::kGeofence) state_.in_geofence = true;
  if (t == ev::kGeofenceExit) state_.in_geofence = false;
  if (t == ev::kLosStart) state_.in_los = true;
  if (t == ev::kLosEnd) state_.in_los = false;
  if (t == ev::kSensorStale || t == ev::kFault) state_.sensor_stale = true;
  if (t == ev::kSensorFresh) state_.sensor_stale = false;
  if (t == ev::kGate || t == ev::kGateMissed) {
    // The detail names the gate ("gate 2 passed in order"): the next one is past it. A gate missed and then
    // flown through again is one gate, not two.
    if (const auto order = recordings::gateOrderOfEvent(e)) {
      state_.next_gate = std::max<std::int64_t>(state_.next_gate, *order + 1);
    } else {
      ++state_.next_gate;
    }
  }
  if (t == ev::kFlightMode) state_.flight_mode = recordings::flightModeOfEvent(e);
  if (t == ev::kAssistOn) state_.assist_on = true;
  if (t == ev::kAssistOff) state_.assist_on = false;
  if (t == ev::kVehicleReset) {
    state_.collision_until_s = -1.0;
  }
}

Eigen::Matrix3d frameAttitude(const recordings::Frame& f) {
  const Eigen::Vector3d& rpy = f.rpy_rad;
  if (!rpy.allFinite()) return Eigen::Matrix3d::Identity();
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

PlaybackRadar::PlaybackRadar(const World& world, double range_m) : sensor_(world, range_m) {}

void PlaybackRadar::sense(const recordings::Frame& f, HudTracker& tracker) {
  if (!f.sensor_valid) {
    tracker.sensed(SensorReading{{}, {}, false}, f);
    return;
  }
  vehicle::VehicleState s;
  s.p_WB = f.p_WB;
  s.q_WB = Eigen::Quaterniond(frameAttitude(f));
  s.v_WB_W = f.v_WB_W;
  tracker.sensed(sensor_.read(f.tick, f.t_s, s), f);
}

HudTimeline timelineOf(const recordings::Session& s) {
  namespace ev = recordings::events;
  using Kind = HudTimeline::Kind;
  HudTimeline tl;
  if (!s.frames.empty()) {
    tl.t0_s = s.frames.front().t_s;
    tl.t1_s = s.frames.back().t_s;
  }
  for (const auto& e : s.events) {
    const std::string& t = e.type;
    Kind k = Kind::kOther;
    if (t == ev::kAssistOn || t == ev::kAssistOff) k = Kind::kAssist;
    if (t == ev::kCollision || t == ev::kGroundContact) k = Kind::kImpact;
    if (t == ev::kGate) k = Kind::kGate;
    if (t == ev::kGateMissed) k = Kind::kGateMissed;
    if (t == ev::kVehicleReset) k = Kind::kReset;
    if (t == ev::kSoiEnter) k = Kind::kSoi;
    if (t == ev::kFlightMode) k = Kind::kFlightMode;
    if (k != Kind::kOther) tl.marks.push_back({e.t_s, k});
  }
  return tl;
}

std::string pointsText(double points) {
  char b[32];
  // One decimal when the points have one (lessons score in halves and tenths), none for whole points.
  if (std::abs(points - std::round(points)) < 0.05) {
    std::snprintf(b, sizeof b, "%.0f", points);
  } else {
    std::snprintf(b, sizeof b, "%.1f", points);
  }
  return b;
}

std::optional<double> stuckFor(const recordings::Summary& m) {
  if (m.outcome != recordings::kOutcomeSafe || !m.stop || m.stop->in_contact) return std::nullopt;
  const double stalled = m.duration_s - m.stop->t_s;
  const double moved = (m.final_position_W - m.stop->p_WB).head<2>().norm();
  if (stalled < kStuckFor_s || moved > kStuckRadius_m) return std::nullopt;
  return stalled;
}

std::string sagatLine(const recordings::Sagat& g) {
  std::size_t items = 0, right = 0;
  std::string per;
  for (std::size_t q = 0; q < recordings::kSagatQueries; ++q) {
    std::size_t n = 0, k = 0;
    for (const auto& p : g.probes)
      for (const auto& it : p.items)
        if (static_cast<std::size_t>(it.query) == q) {
          ++n;
          k += recordings::sagatCorrect(it) ? 1 : 0;
        }
    if (n == 0) continue;
    items += n;
    right += k;
    per += std::string(per.empty() ? "" : ", ") + recordings::kSagatQueryKeys[q] + " " + std::to_string(k) +
           "/" + std::to_string(n);
  }
  return "awareness (SAGAT)  " + std::to_string(right) + " of " + std::to_string(items) +
         " answers right in " + std::to_string(g.probes.size()) +
         (g.probes.size() == 1 ? " probe" : " probes") + ": " + per;
}

ResultsScreen resultsScreen(const recordings::Session& s) {
  using Tone = ResultsScreen::Tone;
  const auto& m = s.summary;
  ResultsScreen r;
  char b[256];
  const int impacts = m.collisions + m.ground_contacts;
  std::string outcome = m.outcome;
  if (const auto stuck = stuckFor(m)) {
    std::snprintf(b, sizeof b, "STUCK: no contact, but no progress for the last %.1f s", *stuck);
    outcome = b;
  } else if (impacts == 0) {
    outcome += ": no contact";
  } else {
    std::snprintf(b, sizeof b, ": %d obstacle contact%s, %d ground contact%s", m.collisions,
                  m.collisions == 1 ? "" : "s", m.ground_contacts, m.ground_contacts == 1 ? "" : "s");
    outcome += b;
  }
  if (m.lesson) {
    const auto& l = *m.lesson;
    r.title = "Lesson " + l.name;
    r.verdict = std::string(l.passed ? "PASSED" : "FAILED") + "  " + pointsText(l.score) + "/" +
                pointsText(l.max_score) + " points";
    r.good = l.passed;
    for (const auto& c : l.criteria) {
      r.lines.push_back({(c.passed ? "ok    " : "FAIL  ") + c.name + "  " + pointsText(c.points) + "/" +
                             pointsText(c.max_points) + "  " + c.detail,
                         c.passed ? Tone::kGood : Tone::kBad});
    }
    for (const auto& [what, points] : l.penalties)
      r.lines.push_back({"penalty  -" + pointsText(points) + "  " + what, Tone::kBad});
    for (const auto& why : l.reasons) r.lines.push_back({"why failed: " + why, Tone::kBad});
    r.lines.push_back({"outcome  " + outcome, impacts ? Tone::kBad : Tone::kPlain});
  } else {
    r.title = s.scenario.name;
    r.verdict = outcome;
    r.good = impacts == 0 && !stuckFor(m);
  }
  const auto& d = m.debrief;
  r.lines.push_back({"Debrief", Tone::kHeading});
  std::snprintf(b, sizeof b, "flight time %.1f s, distance %.1f m, max speed %.1f m/s, max altitude %.1f m",
                d.flight_time_s, d.distance_m, d.max_speed_mps, d.max_altitude_m);
  r.lines.push_back({b, Tone::kPlain});
  std::snprintf(b, sizeof b, "in the assist's field %.1f s, assist authority %.1f %%", d.time_in_field_s,
                100.0 * d.assist_authority_share);
  std::string field = b;
  if (d.closest_approach_m) {
    std::snprintf(b, sizeof b, ", closest approach %.2f m", *d.closest_approach_m);
    field += b;
  }
  if (d.closest_traffic_m) {
    std::snprintf(b, sizeof b, ", nearest traffic %.1f m", *d.closest_traffic_m);
    field += b;
  }
  r.lines.push_back({field, Tone::kPlain});
  if (s.sagat && !s.sagat->probes.empty()) r.lines.push_back({sagatLine(*s.sagat), Tone::kPlain});
  return r;
}

}  // namespace pav::trainer

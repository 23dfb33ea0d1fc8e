#include "recordings/analysis/airspace_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

namespace pav::recordings {

PadTracker::PadTracker(const AirspaceSpec& a, double dt) : airspace_(&a), dt_s_(dt) {}

std::optional<PadEvent> PadTracker::update(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  const AirspaceSpec& a = *airspace_;
  const LandingSpec& l = a.landing;
  double h = 0.0;
  const int over = padAt(a, p, &h);
  const int on = over >= 0 && h <= l.rest_height_m ? over : -1;
  const bool first = first_;
  first_ = false;
  if (over != approach_) {
    approach_ = over;
    descent_mps_ = 0.0;
  }
  if (over >= 0) descent_mps_ = std::max(descent_mps_, -v.z());
  const auto name = [&](int k) { return a.vertiports[static_cast<std::size_t>(k)].name; };
  char buf[200];
  if (resting_ >= 0 && on != resting_) {  // left the pad it rested on
    PadEvent e;
    e.type = events::kTakeoff;
    e.pad = resting_;
    std::snprintf(buf, sizeof buf, " at %.2f m above it", h);
    e.detail = "from " + name(resting_) + (over == resting_ ? std::string(buf) : std::string(""));
    resting_ = -1;
    still_pad_ = -1;
    still_s_ = 0.0;
    return e;
  }
  if (resting_ >= 0) return std::nullopt;
  if (on >= 0 && v.norm() <= l.rest_speed_mps) {
    if (still_pad_ != on) {
      still_pad_ = on;
      still_s_ = 0.0;
    } else {
      still_s_ += dt_s_;
    }
  } else {
    still_pad_ = -1;
    still_s_ = 0.0;
  }
  if (first && still_pad_ >= 0) {  // starts at rest on a pad
    resting_ = still_pad_;
    return std::nullopt;
  }
  if (still_pad_ < 0 || still_s_ + 1e-9 < l.rest_time_s) return std::nullopt;
  resting_ = still_pad_;
  const VertiportSpec& pad = a.vertiports[static_cast<std::size_t>(resting_)];
  PadEvent e;
  e.pad = resting_;
  e.touchdown_mps = descent_mps_;
  e.offset_m = (p.head<2>() - pad.center_W.head<2>()).norm();
  e.type = descent_mps_ <= l.max_touchdown_mps ? events::kLanded : events::kHardLanding;
  std::snprintf(buf, sizeof buf, " at %.2f m from its centre, touchdown %.2f m/s (limit %.2f m/s)",
                e.offset_m, e.touchdown_mps, l.max_touchdown_mps);
  e.detail = "on " + pad.name + buf;
  return e;
}

namespace {

// The episodes the monitor logged as events.
void countEpisodes(std::span<const Event> events, AirspaceMetrics& m) {
  for (const auto& e : events) {
    if (e.type == events::kAirwayExit) ++m.airway_exits;
    if (e.type == events::kWrongWay) ++m.wrong_way_episodes;
    if (e.type == events::kSpeeding) ++m.speeding_episodes;
    if (e.type == events::kConflict) ++m.conflicts;
  }
}

// Airways: from the first frame inside one.
void addAirways(const AirspaceSpec& a, std::span<const Frame> frames, double dt, AirspaceMetrics& m) {
  bool entered = false;
  double ss = 0.0, worst = 0.0;
  std::size_t n = 0;
  for (const auto& f : frames) {
    const double d = airspaceFix(a, f.p_WB, f.v_WB_W).fix.deviation_m;
    if (!entered && d == 0.0) entered = true;
    if (!entered) continue;
    ss += d * d;
    worst = std::max(worst, d);
    ++n;
    if (d > 0.0) m.time_outside_airway_s += dt;
  }
  if (n > 0) {
    m.airway_deviation_rms_m = std::sqrt(ss / static_cast<double>(n));
    m.airway_deviation_max_m = worst;
  }
}

// Gates: each passed once, the first time through; in order if every earlier gate was passed before.
// Returns the frame at which the last gate was passed (0: none).
std::size_t addGates(const std::vector<GateSpec>& gates, std::span<const Frame> frames, AirspaceMetrics& m) {
  m.gates = static_cast<int>(gates.size());
  std::vector<bool> passed(gates.size(), false);
  std::size_t last_gate_frame = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    for (std::size_t i = 0; i < gates.size(); ++i) {
      if (passed[i]) continue;
      const GateCrossing c = gateCrossing(gates[i], frames[k - 1].p_WB, frames[k].p_WB);
      if (!c.crossed || !c.inside) continue;
      passed[i] = true;
      ++m.gates_passed;
      if (std::all_of(passed.begin(), passed.begin() + static_cast<std::ptrdiff_t>(i),
                      [](bool b) { return b; }))
        ++m.gates_in_order;
      last_gate_frame = k;
    }
  }
  m.gates_missed = m.gates - m.gates_passed;
  return last_gate_frame;
}

// Geofences: episodes inside any active one.
void addGeofences(const AirspaceSpec& a, std::span<const Frame> frames, double dt, AirspaceMetrics& m) {
  bool in_fence = false;
  for (const auto& f : frames) {
    double depth = 0.0;
    for (const auto& g : a.geofences) depth = std::max(depth, geofenceDepth(g, f.p_WB, f.t_s));
    const bool now = depth > 0.0;
    if (now && !in_fence) ++m.geofence_violations;
    in_fence = now;
    if (now) m.geofence_time_s += dt;
    m.geofence_max_depth_m = std::max(m.geofence_max_depth_m, depth);
  }
}

// The ideal route's length to the last gate: along the scenario's route up to its point nearest the last
// gate (the gates lie on it), else straight legs from the start through the gates in order.
double idealRouteLength(const AirspaceSpec& a, const std::vector<GateSpec>& gates,
                        const Eigen::Vector3d& start) {
  double ideal = 0.0;
  if (!a.route_W.empty()) {
    double best = std::numeric_limits<double>::infinity(), along = 0.0;
    for (std::size_t k = 1; k < a.route_W.size(); ++k) {
      const Eigen::Vector3d p0 = a.route_W[k - 1], seg = a.route_W[k] - p0;
      const double s = std::clamp((gates.back().center_W - p0).dot(seg) / seg.squaredNorm(), 0.0, 1.0);
      const double d = (p0 + s * seg - gates.back().center_W).norm();
      if (d < best) {
        best = d;
        ideal = along + s * seg.norm();
      }
      along += seg.norm();
    }
  } else {
    Eigen::Vector3d at = start;
    for (const auto& g : gates) {
      ideal += (g.center_W - at).norm();
      at = g.center_W;
    }
  }
  return ideal;
}

// Route: flown from the start to the last gate passed, against the ideal route through the gates in order.
void addRoute(const AirspaceSpec& a, const std::vector<GateSpec>& gates, std::span<const Frame> frames,
              std::size_t last_gate_frame, AirspaceMetrics& m) {
  const double ideal = idealRouteLength(a, gates, frames.front().p_WB);
  m.route_ideal_m = ideal;
  double limit = 0.0;
  for (const auto& w : a.airways) {
    if (w.speed_limit_mps > 0.0) limit = limit > 0.0 ? std::min(limit, w.speed_limit_mps) : w.speed_limit_mps;
  }
  if (limit > 0.0) m.route_ideal_time_s = ideal / limit;
  if (m.gates_passed == m.gates) {
    double flown = 0.0;
    for (std::size_t k = 1; k <= last_gate_frame; ++k) flown += (frames[k].p_WB - frames[k - 1].p_WB).norm();
    m.route_flown_m = flown;
    m.route_efficiency = flown > 0.0 ? ideal / flown : std::optional<double>();
    m.route_time_s = frames[last_gate_frame].t_s - frames.front().t_s;
  }
}

// Vertiports: the tracker's rules over the frames.
void addVertiports(const Scenario& sc, std::span<const Frame> frames, AirspaceMetrics& m) {
  const AirspaceSpec& a = sc.airspace;
  m.has_vertiports = true;
  int destination = -1;
  for (std::size_t i = 0; i < a.vertiports.size(); ++i)
    if (a.vertiports[i].name == a.destination) destination = static_cast<int>(i);
  if (destination >= 0) m.landed_on_destination = 0.0;
  PadTracker pads(a, 1.0 / sc.control_hz);  // the monitor's step
  for (const auto& f : frames) {
    const auto e = pads.update(f.p_WB, f.v_WB_W);
    if (!e) continue;
    if (e->type == std::string_view(events::kTakeoff)) {
      if (++m.takeoffs == 1) m.takeoff_time_s = f.t_s;
      continue;
    }
    const bool soft = e->type == std::string_view(events::kLanded);
    ++(soft ? m.landings : m.hard_landings);
    if (e->pad != destination) continue;
    if (soft) m.landed_on_destination = 1.0;
    m.touchdown_speed_mps = e->touchdown_mps;
    m.landing_offset_m = e->offset_m;
  }
}

// Traffic: the monitor's per-frame separation fields.
void addTraffic(std::span<const Frame> frames, double dt, AirspaceMetrics& m) {
  bool in_los = false;
  for (const auto& f : frames) {
    std::optional<double> sep, intrusion;
    for (const auto& [name, value] : f.extra) {
      if (name == "traffic.separation") sep = value;
      if (name == "traffic.intrusion") intrusion = value;
    }
    if (!sep) continue;
    if (std::isfinite(*sep))
      m.min_traffic_separation_m =
          m.min_traffic_separation_m ? std::min(*m.min_traffic_separation_m, *sep) : *sep;
    const bool los = intrusion && *intrusion > 0.0;
    if (los && !in_los) ++m.los_count;
    in_los = los;
    if (los) {
      m.los_time_s += dt;
      m.max_intrusion = m.max_intrusion ? std::max(*m.max_intrusion, *intrusion) : *intrusion;
    }
  }
}

}  // namespace

AirspaceMetrics computeAirspaceMetrics(const Scenario& sc, std::span<const Frame> frames,
                                       std::span<const Event> events) {
  AirspaceMetrics m;
  const AirspaceSpec& a = sc.airspace;
  m.has_airspace = !a.empty() || !sc.traffic.empty();
  m.has_airways = !a.airways.empty();
  m.has_geofences = !a.geofences.empty();
  m.has_traffic = !sc.traffic.empty();
  m.gates = static_cast<int>(a.gates.size());
  if (!m.has_airspace || frames.empty()) return m;
  const double dt = frames.size() > 1 ? frames[1].t_s - frames[0].t_s : 1.0 / sc.control_hz;
  countEpisodes(events, m);
  if (!a.airways.empty()) addAirways(a, frames, dt, m);
  const auto gates = gatesInOrder(a);
  const std::size_t last_gate_frame = addGates(gates, frames, m);
  addGeofences(a, frames, dt, m);
  if (!gates.empty()) addRoute(a, gates, frames, last_gate_frame, m);
  if (!a.vertiports.empty()) addVertiports(sc, frames, m);
  addTraffic(frames, dt, m);
  return m;
}

}  // namespace pav::recordings

#include "recordings/airspace.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "recordings/polygon.hpp"

namespace pav::recordings {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

// The band of altitudes for a heading: the first layer holding it, cut to [floor, ceiling]; without layers
// (or none holding it) the airway's own band.
void band(std::span<const AltitudeLayer> layers, double heading, double floor, double ceiling, double& lo,
          double& hi) {
  lo = floor;
  hi = ceiling;
  for (const auto& l : layers) {
    if (!inHeadingBand(heading, l.heading_from_deg, l.heading_to_deg)) continue;
    lo = std::max(floor, l.floor_m);
    hi = std::min(ceiling, l.ceiling_m);
    return;
  }
}

double excess(double z, double lo, double hi) {
  if (hi < lo) return std::numeric_limits<double>::infinity();  // a layer outside the airway: no room
  return std::max({0.0, lo - z, z - hi});
}

}  // namespace

double compassHeadingDeg(const Eigen::Vector2d& d) {
  double h = std::atan2(d.x(), d.y()) * kDegPerRad;
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? 0.0 : h;
}

bool inHeadingBand(double h, double from, double to) {
  if (from <= to) return h >= from && h < to;
  return h >= from || h < to;  // wraps through north
}

CorridorFix corridorFix(const AirwaySpec& w, std::span<const AltitudeLayer> layers, const Eigen::Vector3d& p,
                        const Eigen::Vector3d& v) {
  CorridorFix best;
  best.deviation_m = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d q = p.head<2>();
  for (std::size_t i = 0; i + 1 < w.polyline_W.size(); ++i) {
    const Eigen::Vector2d a = w.polyline_W[i], b = w.polyline_W[i + 1];
    const Eigen::Vector2d dir = (b - a).normalized();
    const double lateral = segmentDistance(q, a, b);
    const double along_speed = v.head<2>().dot(dir);
    const double forward = compassHeadingDeg(dir), backward = compassHeadingDeg(-dir);
    CorridorFix f;
    f.lateral_m = lateral;
    f.wrong_way = !w.two_way && along_speed < -0.5;
    double lo = 0.0, hi = 0.0;
    if (!w.two_way || along_speed > 0.5) {
      band(layers, forward, w.floor_m, w.ceiling_m, lo, hi);
    } else if (along_speed < -0.5) {
      band(layers, backward, w.floor_m, w.ceiling_m, lo, hi);
    } else {
      // Hovering or crossing: whichever direction's layer is nearer.
      double lo2 = 0.0, hi2 = 0.0;
      band(layers, forward, w.floor_m, w.ceiling_m, lo, hi);
      band(layers, backward, w.floor_m, w.ceiling_m, lo2, hi2);
      if (excess(p.z(), lo2, hi2) < excess(p.z(), lo, hi)) {
        lo = lo2;
        hi = hi2;
      }
    }
    f.floor_m = lo;
    f.ceiling_m = hi;
    f.deviation_m = std::hypot(std::max(0.0, lateral - w.half_width_m), excess(p.z(), lo, hi));
    if (f.deviation_m < best.deviation_m) best = f;
  }
  return best;
}

AirspaceFix airspaceFix(const AirspaceSpec& a, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  AirspaceFix out;
  out.fix.deviation_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < a.airways.size(); ++i) {
    const CorridorFix f = corridorFix(a.airways[i], a.layers, p, v);
    if (f.deviation_m < out.fix.deviation_m) {
      out.airway = static_cast<int>(i);
      out.fix = f;
    }
  }
  return out;
}

GateCrossing gateCrossing(const GateSpec& g, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  GateCrossing c;
  const double h = g.heading_deg / kDegPerRad;
  const Eigen::Vector3d n(std::sin(h), std::cos(h), 0.0), right(std::cos(h), -std::sin(h), 0.0);
  const double s0 = n.dot(from - g.center_W), s1 = n.dot(to - g.center_W);
  if (!(s0 < 0.0 && s1 >= 0.0)) return c;
  c.crossed = true;
  c.fraction = -s0 / (s1 - s0);
  const Eigen::Vector3d x = from + c.fraction * (to - from);
  c.lateral_m = right.dot(x - g.center_W);
  c.vertical_m = x.z() - g.center_W.z();
  c.inside = std::abs(c.lateral_m) <= 0.5 * g.size_m.x() && std::abs(c.vertical_m) <= 0.5 * g.size_m.y();
  return c;
}

double geofenceDepth(const GeofenceSpec& f, const Eigen::Vector3d& p, double t) {
  if (t < f.active_from_s || t >= f.active_until_s) return 0.0;
  if (p.z() < f.floor_m || p.z() > f.ceiling_m) return 0.0;
  // The polygon routines the prism buildings use (recordings/polygon.hpp).
  if (!insidePolygon(f.polygon_W, p.head<2>())) return 0.0;
  return std::min({distanceToBoundary(f.polygon_W, p.head<2>()), p.z() - f.floor_m, f.ceiling_m - p.z()});
}

int padAt(const AirspaceSpec& a, const Eigen::Vector3d& p, double* height_m) {
  for (std::size_t i = 0; i < a.vertiports.size(); ++i) {
    const VertiportSpec& v = a.vertiports[i];
    const double h = p.z() - v.center_W.z();
    if (h > a.landing.approach_height_m || h < -a.landing.rest_height_m) continue;
    // The pad's axes: along its heading (compass: 0 = +y) and across.
    const double psi = v.heading_deg * M_PI / 180.0;
    const Eigen::Vector2d along(std::sin(psi), std::cos(psi)), across(along.y(), -along.x());
    const Eigen::Vector2d d = p.head<2>() - v.center_W.head<2>();
    if (std::abs(d.dot(along)) > 0.5 * v.size_m.x() || std::abs(d.dot(across)) > 0.5 * v.size_m.y()) continue;
    if (height_m) *height_m = h;
    return static_cast<int>(i);
  }
  return -1;
}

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

std::vector<GateSpec> gatesInOrder(const AirspaceSpec& a) {
  std::vector<GateSpec> g = a.gates;
  std::stable_sort(g.begin(), g.end(), [](const auto& x, const auto& y) { return x.order < y.order; });
  return g;
}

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
  for (const auto& e : events) {
    if (e.type == events::kAirwayExit) ++m.airway_exits;
    if (e.type == events::kWrongWay) ++m.wrong_way_episodes;
    if (e.type == events::kSpeeding) ++m.speeding_episodes;
    if (e.type == events::kConflict) ++m.conflicts;
  }
  // Airways: from the first frame inside one.
  if (!a.airways.empty()) {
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
  const auto gates = gatesInOrder(a);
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
  // Geofences: episodes inside any active one.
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
  // Route: flown from the start to the last gate passed, against straight legs through the gates in order.
  if (!gates.empty()) {
    double ideal = 0.0;
    if (!a.route_W.empty()) {
      // The route's length up to the point nearest the last gate (the gates lie on it).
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
      Eigen::Vector3d at = frames.front().p_WB;
      for (const auto& g : gates) {
        ideal += (g.center_W - at).norm();
        at = g.center_W;
      }
    }
    m.route_ideal_m = ideal;
    double limit = 0.0;
    for (const auto& w : a.airways) {
      if (w.speed_limit_mps > 0.0)
        limit = limit > 0.0 ? std::min(limit, w.speed_limit_mps) : w.speed_limit_mps;
    }
    if (limit > 0.0) m.route_ideal_time_s = ideal / limit;
    if (m.gates_passed == m.gates) {
      double flown = 0.0;
      for (std::size_t k = 1; k <= last_gate_frame; ++k)
        flown += (frames[k].p_WB - frames[k - 1].p_WB).norm();
      m.route_flown_m = flown;
      m.route_efficiency = flown > 0.0 ? ideal / flown : std::optional<double>();
      m.route_time_s = frames[last_gate_frame].t_s - frames.front().t_s;
    }
  }
  // Vertiports: the tracker's rules over the frames.
  if (!a.vertiports.empty()) {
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
  return m;
}

}  // namespace pav::recordings

#include "recordings/scenario/airspace_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "recordings/scenario/polygon.hpp"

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
  // The polygon routines the prism buildings use (recordings/scenario/polygon.hpp).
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

std::vector<GateSpec> gatesInOrder(const AirspaceSpec& a) {
  std::vector<GateSpec> g = a.gates;
  std::stable_sort(g.begin(), g.end(), [](const auto& x, const auto& y) { return x.order < y.order; });
  return g;
}

}  // namespace pav::recordings

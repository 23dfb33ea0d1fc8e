#include "trainer/report/map_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/units.hpp"
#include "recordings/scenario/traffic_path.hpp"
#include "trainer/report/html.hpp"
#include "trainer/report/svg.hpp"
#include "trainer/world/city.hpp"
#include "trainer/world/traffic.hpp"

namespace pav::report {
namespace {

struct Box2 {
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  bool valid() const { return hi_x >= lo_x && hi_y >= lo_y; }
  bool intersects(double ax, double bx, double ay, double by) const {
    return bx >= lo_x && ax <= hi_x && by >= lo_y && ay <= hi_y;
  }
};

// One map as it is drawn: its data, its vertical axis, the range it shows and its plot area.
struct MapView {
  const MapInput& in;
  bool side;
  int v;  // the vertical axis: z or y
  Box2 b;
  Frame f{};
  double vert(const Eigen::Vector3d& p) const { return p[v]; }
  std::string P(double x, double y) const { return num(f.sx(x)) + "," + num(f.sy(y)); }
  std::string rect(double ax, double bx, double ay, double by, const std::string& style) const {
    const double x0 = f.sx(std::min(ax, bx)), x1 = f.sx(std::max(ax, bx));
    const double y0 = f.sy(std::max(ay, by)), y1 = f.sy(std::min(ay, by));
    return "<rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(std::max(x1 - x0, 1.0)) +
           "\" height=\"" + num(std::max(y1 - y0, 1.0)) + "\" " + style + "/>";
  }
};

// What the map holds, padded.
Box2 dataBox(const MapInput& in, bool side) {
  const auto& sc = in.scenario;
  const int v = side ? 2 : 1;
  Box2 b;
  for (const auto& p : in.path) b.add(p.p_W.x(), p.p_W[v]);
  for (const auto& o : sc.obstacles) {
    b.add(o.center_W.x() - 0.5 * o.size_m.x(), o.center_W[v] - 0.5 * o.size_m[v]);
    b.add(o.center_W.x() + 0.5 * o.size_m.x(), o.center_W[v] + 0.5 * o.size_m[v]);
  }
  for (const auto& g : sc.airspace.gates) b.add(g.center_W.x(), g.center_W[v]);
  for (const auto& r : sc.airspace.route_W) b.add(r.x(), r[v]);
  for (const auto& p : sc.airspace.vertiports) b.add(p.center_W.x(), p.center_W[v]);
  if (side) b.add(b.valid() ? b.lo_x : 0.0, 0.0);  // the ground in view
  if (!b.valid()) b = {0.0, 1.0, 0.0, 1.0};
  const double pad = 0.06 * std::max({b.hi_x - b.lo_x, b.hi_y - b.lo_y, 4.0});
  b.lo_x -= pad, b.hi_x += pad, b.hi_y += pad;
  b.lo_y -= side ? 0.0 : pad;
  if (side) b.lo_y = std::min(b.lo_y, -0.04 * (b.hi_y - b.lo_y));  // a strip of ground
  return b;
}

std::vector<LegendEntry> legendOf(const MapInput& in, bool side, bool buildings, bool traffic,
                                  std::size_t n_impacts) {
  const auto& a = in.scenario.airspace;
  std::vector<LegendEntry> legend = {
      {"trajectory (colour: time, bar at right)", viridis(0.5), LegendEntry::kLine},
      {"start", Rgb{44, 160, 44}, LegendEntry::kMarker}};
  if (n_impacts)
    legend.push_back({"impact (" + std::to_string(n_impacts) + ")", Rgb{214, 39, 40}, LegendEntry::kMarker});
  if (buildings) legend.push_back({trainer::buildingLegend(side), Rgb{120, 120, 120}, LegendEntry::kBox});
  const auto& obs = in.scenario.obstacles;
  if (!obs.empty()) {
    const bool moving = std::any_of(obs.begin(), obs.end(), [](const auto& b) { return b.moving(); });
    legend.push_back(
        {moving ? "obstacle (moving ones: at t = 0)" : "obstacle", Rgb{150, 110, 60}, LegendEntry::kBox});
  }
  if (!a.airways.empty()) legend.push_back({"airway corridor", Rgb{70, 130, 220}, LegendEntry::kBox});
  if (!a.route_W.empty()) legend.push_back({"ideal route", Rgb{30, 30, 30}, LegendEntry::kDashed});
  if (!a.gates.empty()) legend.push_back({"gate (number: order)", Rgb{230, 120, 0}, LegendEntry::kLine});
  if (!a.geofences.empty()) legend.push_back({"geofence", Rgb{200, 0, 0}, LegendEntry::kDashed});
  if (traffic) legend.push_back({"traffic PAV route", Rgb{160, 60, 160}, LegendEntry::kDotted});
  if (!a.vertiports.empty())
    legend.push_back({"vertiport (H: origin / destination)", Rgb{40, 40, 46}, LegendEntry::kBox});
  if (side) legend.push_back({"ground z = 0", Rgb{140, 110, 80}, LegendEntry::kBox});
  return legend;
}

// Equal scales: the plot's height follows the vertical span, within [200, 620] px, and the shorter span grows
// to keep a metre a metre. Returns the plot's height; exaggeration > 1: heights stretched.
double fitPlot(Box2& b, bool side, double plot_w, double& exaggeration) {
  double plot_h = plot_w * (b.hi_y - b.lo_y) / (b.hi_x - b.lo_x);
  exaggeration = 1.0;
  if (plot_h < 200 && side) {
    // A long flat flight seen from the side: heights stretched to 200 px (said in the title) rather than a
    // strip of a few pixels or a sky of empty metres.
    exaggeration = 200 / plot_h;
    plot_h = 200;
  } else if (plot_h < 160) {
    const double grow = (160 / plot_w * (b.hi_x - b.lo_x) - (b.hi_y - b.lo_y)) / 2;
    b.lo_y -= grow, b.hi_y += grow;
    plot_h = 160;
  } else if (plot_h > 620) {
    const double grow = (620 / plot_w * (b.hi_y - b.lo_y) - (b.hi_x - b.lo_x)) / 2;
    b.lo_x -= grow, b.hi_x += grow;
    plot_h = 620;
  }
  return plot_h;
}

std::string groundLayer(const MapView& m) {
  if (!m.side) return "";
  return "<g data-series=\"ground\">" +
         m.rect(m.b.lo_x, m.b.hi_x, m.b.lo_y, 0.0, "fill=\"#8c6e50\" fill-opacity=\"0.35\"") + "</g>";
}

std::string geofenceLayer(const MapView& m) {
  const auto& geofences = m.in.scenario.airspace.geofences;
  if (geofences.empty()) return "";
  std::string o =
      "<g data-series=\"geofences\" fill=\"#c80000\" fill-opacity=\"0.08\" stroke=\"#c80000\" "
      "stroke-dasharray=\"6 3\">";
  for (const auto& g : geofences) {
    if (m.side) {
      double lo = 1e300, hi = -1e300;
      for (const auto& q : g.polygon_W) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
      o += m.rect(lo, hi, g.floor_m, std::min(g.ceiling_m, m.b.hi_y + 1.0), "");
    } else {
      std::string pts;
      for (const auto& q : g.polygon_W) pts += m.P(q.x(), q.y()) + " ";
      o += "<polygon points=\"" + pts + "\"><title>geofence " + esc(g.name) + "</title></polygon>";
    }
  }
  return o + "</g>";
}

std::string airwayLayer(const MapView& m) {
  const auto& airways = m.in.scenario.airspace.airways;
  if (airways.empty()) return "";
  std::string o = "<g data-series=\"airways\">";
  const double scale = (m.f.x1 - m.f.x0) / (m.b.hi_x - m.b.lo_x);
  for (const auto& a : airways) {
    if (m.side) {
      double lo = 1e300, hi = -1e300;
      for (const auto& q : a.polyline_W) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
      o += m.rect(lo, hi, a.floor_m, a.ceiling_m,
                  "fill=\"#4682dc\" fill-opacity=\"0.10\" stroke=\"#4682dc\" stroke-opacity=\"0.4\"");
    } else {
      std::string pts;
      for (const auto& q : a.polyline_W) pts += m.P(q.x(), q.y()) + " ";
      o += "<polyline points=\"" + pts +
           "\" fill=\"none\" stroke=\"#4682dc\" stroke-opacity=\"0.18\" stroke-width=\"" +
           num(2 * a.half_width_m * scale) + "\"><title>airway " + esc(a.name) + "</title></polyline>";
      o += "<polyline points=\"" + pts +
           "\" fill=\"none\" stroke=\"#4682dc\" stroke-opacity=\"0.6\" stroke-dasharray=\"8 6\"/>";
    }
  }
  return o + "</g>";
}

// The buildings of trainer::buildingOutlines in view: from above grey by height (darker: taller), from the
// side translucent.
std::string buildingLayer(const MapView& m, const std::vector<recordings::BuildingSpec>& buildings) {
  if (buildings.empty()) return "";
  std::vector<Eigen::Vector3d> path;
  for (const auto& p : m.in.path) path.push_back(p.p_W);
  std::string o = "<g data-series=\"buildings\" stroke=\"#666\" stroke-width=\"0.5\">";
  for (const auto& bl : trainer::buildingOutlines(buildings, m.side, path)) {
    double ax = bl.corners.front().x(), bx = ax, ay = bl.corners.front().y(), by = ay;
    for (const auto& q : bl.corners) {
      ax = std::min(ax, q.x()), bx = std::max(bx, q.x()), ay = std::min(ay, q.y()), by = std::max(by, q.y());
    }
    if (!m.b.intersects(ax, bx, ay, by)) continue;
    const int grey = static_cast<int>(std::lround(215 - 120 * bl.height_share));
    char fill[16];
    std::snprintf(fill, sizeof fill, "#%02x%02x%02x", grey, grey, grey);
    const std::string style =
        m.side ? "fill=\"#888\" fill-opacity=\"0.35\"" : std::string("fill=\"") + fill + "\"";
    if (bl.rectangle) {
      o += m.rect(ax, bx, ay, by, style);
      continue;
    }
    std::string pts;
    for (const auto& q : bl.corners) pts += m.P(q.x(), q.y()) + " ";
    o += "<polygon points=\"" + pts + "\" " + style + "/>";
  }
  return o + "</g>";
}

std::string obstacleLayer(const MapView& m) {
  const auto& obstacles = m.in.scenario.obstacles;
  if (obstacles.empty()) return "";
  const int v = m.v;
  std::string o = "<g data-series=\"obstacles\" fill=\"#966e3c\" fill-opacity=\"0.55\" stroke=\"#5a4020\">";
  for (const auto& ob : obstacles) {
    o += m.rect(ob.center_W.x() - 0.5 * ob.size_m.x(), ob.center_W.x() + 0.5 * ob.size_m.x(),
                ob.center_W[v] - 0.5 * ob.size_m[v], ob.center_W[v] + 0.5 * ob.size_m[v], "");
  }
  return o + "</g>";
}

std::string trafficLayer(const MapView& m, const std::vector<recordings::TrafficPavSpec>& traffic) {
  if (traffic.empty()) return "";
  std::string o =
      "<g data-series=\"traffic\" fill=\"none\" stroke=\"#a03ca0\" stroke-dasharray=\"2 3\" "
      "stroke-opacity=\"0.7\">";
  for (const auto& t : traffic) {
    std::string pts;
    if (recordings::hasTurns(t)) {  // the path it flies, its fly-by and fly-over arcs, every half second
      const auto path = recordings::trafficPath(t, "traffic");
      for (double at = path.t_begin_s;; at = std::min(at + 0.5, path.t_end_s)) {
        const Eigen::Vector3d p = recordings::pathAt(path, at).p_W;
        pts += m.P(p.x(), m.vert(p)) + " ";
        if (at >= path.t_end_s) break;
      }
    } else {
      for (const auto& r : t.route) pts += m.P(r.p_W.x(), m.vert(r.p_W)) + " ";
    }
    o +=
        "<polyline points=\"" + pts + "\"><title>traffic PAV " + std::to_string(t.id) + "</title></polyline>";
  }
  return o + "</g>";
}

std::string routeLayer(const MapView& m) {
  const auto& route = m.in.scenario.airspace.route_W;
  if (route.empty()) return "";
  std::string pts;
  for (const auto& r : route) pts += m.P(r.x(), m.vert(r)) + " ";
  return "<g data-series=\"route\"><polyline points=\"" + pts +
         "\" fill=\"none\" stroke=\"#1e1e1e\" stroke-dasharray=\"6 4\" stroke-width=\"1\"/></g>";
}

std::string gateLayer(const MapView& m) {
  const auto& gates = m.in.scenario.airspace.gates;
  if (gates.empty()) return "";
  const Frame& f = m.f;
  std::string o =
      "<g data-series=\"gates\" stroke=\"#e67800\" stroke-width=\"3\" fill=\"#e67800\" font-size=\"11\">";
  for (const auto& g : gates) {
    const double h = core::degToRad(g.heading_deg);
    const Eigen::Vector2d across(std::cos(h), -std::sin(h));  // perpendicular to the heading (sin h, cos h)
    const Eigen::Vector2d a = g.center_W.head<2>() - 0.5 * g.size_m.x() * across,
                          c = g.center_W.head<2>() + 0.5 * g.size_m.x() * across;
    if (m.side) {
      o += m.rect(std::min(a.x(), c.x()), std::max(a.x(), c.x()), g.center_W.z() - 0.5 * g.size_m.y(),
                  g.center_W.z() + 0.5 * g.size_m.y(), "fill-opacity=\"0.3\" stroke-width=\"2\"");
    } else {
      o += "<line x1=\"" + num(f.sx(a.x())) + "\" y1=\"" + num(f.sy(a.y())) + "\" x2=\"" + num(f.sx(c.x())) +
           "\" y2=\"" + num(f.sy(c.y())) + "\"/>";
    }
    o += "<text x=\"" + num(f.sx(g.center_W.x()) + 5) + "\" y=\"" + num(f.sy(m.vert(g.center_W)) - 6) +
         "\" stroke=\"none\">" + std::to_string(g.order) + "</text>";
  }
  return o + "</g>";
}

std::string vertiport(const MapView& m, const recordings::VertiportSpec& p) {
  const auto& a = m.in.scenario.airspace;
  const Frame& f = m.f;
  const double h = core::degToRad(p.heading_deg);
  const Eigen::Vector2d along(std::sin(h), std::cos(h)), across(along.y(), -along.x());
  const Eigen::Vector2d c = p.center_W.head<2>();
  const double hl = 0.5 * p.size_m.x(), hw = 0.5 * p.size_m.y();
  const std::string mark = p.name == a.origin ? " (origin)" : p.name == a.destination ? " (destination)" : "";
  std::string o;
  if (m.side) {
    const double ext = std::abs(along.x()) * hl + std::abs(across.x()) * hw;
    o += m.rect(c.x() - ext, c.x() + ext, p.center_W.z() - 0.3, p.center_W.z(),
                "fill=\"#28282e\" stroke=\"#ffffff\"");
  } else {
    std::string pts;
    for (const auto& [u, w] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
      const Eigen::Vector2d q = c + u * hl * along + w * hw * across;
      pts += num(f.sx(q.x())) + "," + num(f.sy(q.y())) + " ";
    }
    o += "<polygon points=\"" + pts + "\" fill=\"#28282e\" stroke=\"#ffffff\" stroke-width=\"1.5\"/>";
  }
  return o + "<text x=\"" + num(f.sx(c.x()) - 4) + "\" y=\"" +
         num(f.sy(m.side ? p.center_W.z() : c.y()) + 4) + "\" fill=\"" +
         std::string(p.name == a.destination ? "#e67800" : "#ffffff") +
         "\" font-weight=\"bold\">H<title>vertiport " + esc(p.name + mark) + "</title></text>";
}

std::string vertiportLayer(const MapView& m) {
  const auto& vertiports = m.in.scenario.airspace.vertiports;
  if (vertiports.empty()) return "";
  std::string o = "<g data-series=\"vertiports\" font-size=\"11\">";
  for (const auto& p : vertiports) o += vertiport(m, p);
  return o + "</g>";
}

// The first and last time of the path (the colour bar's range).
std::pair<double, double> pathTimes(const std::vector<PathSample>& path) {
  return {path.empty() ? 0.0 : path.front().t_s, path.empty() ? 1.0 : path.back().t_s};
}

// The trajectory in about 64 pieces, each coloured by its time, and its start.
std::string trajectoryLayer(const MapView& m) {
  const auto& path = m.in.path;
  const auto [t0, t1] = pathTimes(path);
  std::string o =
      "<g data-series=\"trajectory\" fill=\"none\" stroke-width=\"2.2\" stroke-linejoin=\"round\">";
  const std::size_t pieces = 64, per = std::max<std::size_t>(1, (path.size() + pieces - 1) / pieces);
  for (std::size_t i = 0; i + 1 < path.size(); i += per) {
    std::string pts;
    const std::size_t end = std::min(i + per, path.size() - 1);
    for (std::size_t k = i; k <= end; ++k) pts += m.P(path[k].p_W.x(), m.vert(path[k].p_W)) + " ";
    const double tm = 0.5 * (path[i].t_s + path[end].t_s);
    o += "<polyline points=\"" + pts + "\" stroke=\"" + hex(viridis((tm - t0) / std::max(t1 - t0, 1e-9))) +
         "\"/>";
  }
  o += "</g>";
  if (!path.empty()) {
    o += "<g data-series=\"start\"><circle cx=\"" + num(m.f.sx(path.front().p_W.x())) + "\" cy=\"" +
         num(m.f.sy(m.vert(path.front().p_W))) +
         "\" r=\"5\" fill=\"#2ca02c\" stroke=\"#fff\"><title>start</title></circle></g>";
  }
  return o;
}

std::string impactLayer(const MapView& m, std::size_t n_impacts) {
  if (!n_impacts) return "";
  std::string o = "<g data-series=\"impacts\" stroke=\"#d62728\" stroke-width=\"2.5\">";
  for (const auto& e : m.in.events) {
    if (!e.impact) continue;
    const double x = m.f.sx(e.impact->p_W.x()), y = m.f.sy(m.vert(e.impact->p_W));
    o += "<path d=\"M" + num(x - 5) + " " + num(y - 5) + "L" + num(x + 5) + " " + num(y + 5) + "M" +
         num(x - 5) + " " + num(y + 5) + "L" + num(x + 5) + " " + num(y - 5) + "\"><title>" + esc(e.type) +
         " at t = " + num(e.t_s) + " s, " + num(e.impact->speed_mps) + " m/s</title></path>";
  }
  return o + "</g>";
}

// The colour bar: t from the first to the last frame drawn.
std::string colourBar(const MapView& m, const std::string& id) {
  const Frame& f = m.f;
  const auto [t0, t1] = pathTimes(m.in.path);
  const double bx = f.x1 + 18, bw = 14;
  std::string o = "<defs><linearGradient id=\"tbar-" + id + "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int k = 0; k <= 8; ++k) {
    o += "<stop offset=\"" + num(k / 8.0) + "\" stop-color=\"" + hex(viridis(k / 8.0)) + "\"/>";
  }
  o += "</linearGradient></defs><rect x=\"" + num(bx) + "\" y=\"" + num(f.y0) + "\" width=\"" + num(bw) +
       "\" height=\"" + num(f.y1 - f.y0) + "\" fill=\"url(#tbar-" + id + ")\" stroke=\"#888\"/>";
  o += "<g font-size=\"10\">";
  for (double fr : {0.0, 0.5, 1.0}) {
    o += "<text x=\"" + num(bx + bw + 3) + "\" y=\"" + num(f.y1 - fr * (f.y1 - f.y0) + 4) + "\">" +
         num(t0 + fr * (t1 - t0)) + "</text>";
  }
  return o + "<text x=\"" + num(bx - 2) + "\" y=\"" + num(f.y0 - 6) + "\" font-size=\"11\">t [s]</text></g>";
}

}  // namespace

std::string mapSvg(const MapInput& in, bool side) {
  const auto& sc = in.scenario;
  MapView m{in, side, side ? 2 : 1, dataBox(in, side)};
  const auto buildings = trainer::cityBuildings(sc.city);
  const auto traffic = trainer::trafficPavs(sc);
  std::size_t n_impacts = 0;
  for (const auto& e : in.events) n_impacts += e.impact ? 1 : 0;
  const auto legend = legendOf(in, side, !buildings.empty(), !traffic.empty(), n_impacts);
  const int legend_h = layoutLegend(legend, kWidth, nullptr, kTitle);
  const double bar_w = 60;  // the colour bar at the right
  const double plot_w = kWidth - kLeft - kRight - bar_w;
  double exaggeration = 1.0;
  const double plot_h = fitPlot(m.b, side, plot_w, exaggeration);
  const int height = static_cast<int>(kTitle + legend_h + plot_h + kBottom);
  m.f = Frame{kLeft,
              kLeft + plot_w,
              static_cast<double>(kTitle + legend_h),
              kTitle + legend_h + plot_h,
              m.b.lo_x,
              m.b.hi_x,
              m.b.lo_y,
              m.b.hi_y};
  const std::string id = side ? "map-side" : "map-top";
  const std::string title =
      sc.name + ": trajectory from " + (side ? "the side (x-z)" : "above (x-y)") + ", " + in.outcome +
      ", assist " + (sc.assist ? "on" : "off") +
      (exaggeration > 1.05 ? ", heights stretched " + num(std::round(exaggeration * 10) / 10) + "x" : "");
  std::string o = open(id, title, kWidth, height);
  layoutLegend(legend, kWidth, &o, kTitle);
  const Frame& f = m.f;
  o += "<defs><clipPath id=\"clip-" + id + "\"><rect x=\"" + num(f.x0) + "\" y=\"" + num(f.y0) +
       "\" width=\"" + num(f.x1 - f.x0) + "\" height=\"" + num(f.y1 - f.y0) + "\"/></clipPath></defs>";
  o += axes(f, "x [m] (world ENU, east)", side ? "z [m] (up)" : "y [m] (north)", true);
  // Geofences, then airways (translucent), then buildings; the trajectory on top.
  o += "<g clip-path=\"url(#clip-" + id + ")\">" + groundLayer(m) + geofenceLayer(m) + airwayLayer(m) +
       buildingLayer(m, buildings) + obstacleLayer(m) + trafficLayer(m, traffic) + routeLayer(m) +
       gateLayer(m) + vertiportLayer(m) + trajectoryLayer(m) + impactLayer(m, n_impacts) + "</g>";
  return o + colourBar(m, id) + "</svg>";
}

}  // namespace pav::report

#include "trainer/report/report.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <tuple>

#include "haptics/stats.hpp"
#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/json/json_flat.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/traffic_path.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/output_policy.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/render/flight_plot.hpp"
#include "trainer/report/svg.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/haptics.hpp"
#include "trainer/session/version.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/index.hpp"
#include "trainer/study/lessons.hpp"
#include "trainer/world/city.hpp"
#include "trainer/world/traffic.hpp"

namespace pav::report {

void MinMaxDecimator::add(double t, double y) {
  if (n_ == 0) t_first_ = t;
  ++n_;
  if (std::isfinite(y)) {
    if (!any_finite_ || y < y_min_) y_min_ = y, t_min_ = t;
    if (!any_finite_ || y > y_max_) y_max_ = y, t_max_ = t;
    any_finite_ = true;
  }
  if (n_ == per_bucket_) flush();
}

void MinMaxDecimator::flush() {
  if (n_ == 0) return;
  if (!any_finite_) {
    t_.push_back(t_first_), y_.push_back(std::nan(""));
  } else if (t_min_ == t_max_) {
    t_.push_back(t_min_), y_.push_back(y_min_);
  } else if (t_min_ < t_max_) {
    t_.push_back(t_min_), y_.push_back(y_min_), t_.push_back(t_max_), y_.push_back(y_max_);
  } else {
    t_.push_back(t_max_), y_.push_back(y_max_), t_.push_back(t_min_), y_.push_back(y_min_);
  }
  n_ = 0;
  any_finite_ = false;
}

void MinMaxDecimator::finish() {
  flush();
}

std::size_t framesPerBucket(std::size_t expected_frames, std::size_t buckets) {
  if (buckets == 0) return 1;
  return std::max<std::size_t>(1, (expected_frames + buckets - 1) / buckets);
}

namespace {

namespace fs = std::filesystem;
using recordings::ConfigError;
constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 1000;

// ---------------------------------------------------------------------------------------------------------
// HTML pieces

std::string pageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         // Nothing is fetched: no script, no external style, font or image; the favicon request a browser
         // makes on its own is answered by an empty data: URL (no console error when opened from disk).
         "<link rel=\"icon\" href=\"data:,\">"
         "<title>" +
         esc(title) +
         "</title><style>"
         "body{font-family:sans-serif;margin:0 auto;max-width:1040px;padding:12px 20px;color:#222}"
         "h1{font-size:22px;margin:8px 0}h2{font-size:17px;margin:26px 0 6px;border-bottom:1px solid #ccc}"
         "table{border-collapse:collapse;font-size:13px;margin:6px 0}"
         "td,th{border:1px solid #ddd;padding:2px 7px;text-align:left;vertical-align:top}"
         "th{background:#f3f3f3}td.n{text-align:right;font-variant-numeric:tabular-nums}"
         "table.safety td{white-space:nowrap}"
         "svg.chart{display:block;margin:8px 0;background:#fff}"
         ".grid{display:flex;flex-wrap:wrap;gap:0 16px}.note{color:#555;font-size:13px}"
         ".SAFE{color:#1a7f1a;font-weight:bold}.CONTACT{color:#b26b00;font-weight:bold}"
         ".CRASH{color:#c01818;font-weight:bold}"
         ".incomplete{color:#c01818;font-weight:bold}.complete{color:#1a7f1a;font-weight:bold}"
         ".warning{border-left:4px solid #b26b00;padding:2px 10px;background:#fff8ec}"
         "</style></head><body>\n";
}

std::string pageFoot(const std::string& note) {
  return "<p class=\"note\">" + esc(note) + " Written by pavtrainer " + esc(trainer::kVersion) + " (" +
         esc(trainer::kCommit) + ").</p>\n</body></html>\n";
}

struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;  // cells already escaped HTML
  std::string cls;
};

std::string tableHtml(const Table& t) {
  std::string s = "<table" + (t.cls.empty() ? std::string() : " class=\"" + t.cls + "\"") + ">";
  if (!t.head.empty()) {
    s += "<tr>";
    for (const auto& h : t.head) s += "<th>" + esc(h) + "</th>";
    s += "</tr>";
  }
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (std::size_t i = 0; i < r.size(); ++i) {
      // Right-aligned: a cell that is one number (with its unit at most), not a sentence that starts with
      // one.
      char* end = nullptr;
      std::strtod(r[i].c_str(), &end);
      const bool numeric =
          !t.head.empty() && !r[i].empty() && end != r[i].c_str() &&
          (*end == '\0' || (*end == ' ' && std::string_view(end + 1).find(' ') == std::string_view::npos));
      s += numeric && i > 0 ? "<td class=\"n\">" + r[i] + "</td>" : "<td>" + r[i] + "</td>";
    }
    s += "</tr>";
  }
  return s + "</table>\n";
}

std::string opt(const std::optional<double>& v, const char* unit = "") {
  if (!v || !std::isfinite(*v)) return "n/a";
  return num(*v) + (*unit ? std::string(" ") + unit : "");
}

std::string yesNo(bool b) {
  return b ? "yes" : "no";
}

// ---------------------------------------------------------------------------------------------------------
// One session, read once.

struct PathSample {
  double t_s;
  Eigen::Vector3d p_W;
};

struct DecimatedPanel {
  avoidance::PlotPanel panel;  // labels, colours, guides and ranges; y values: the decimated ones (for fit)
  std::vector<MinMaxDecimator> series;
};

class SessionPass final : public recordings::SessionVisitor {
 public:
  explicit SessionPass(const ReportOptions& o) : o_(o) {}

  void header(const recordings::Session& h) override {
    h_ = h;
    const auto& sc = h_.scenario;
    expected_ = static_cast<std::size_t>(std::max(0.0, std::ceil(sc.duration_s * sc.control_hz))) + 1;
    per_bucket_ = framesPerBucket(expected_, o_.time_buckets);
    stride_ = framesPerBucket(expected_, o_.path_points);
    scratch_flight_ = trainer::flightPanels(sc);
    scratch_cmd_ = trainer::commandPanels();
    for (const auto& p : scratch_flight_)
      flight_.push_back({p, std::vector(p.series.size(), MinMaxDecimator(per_bucket_))});
    for (const auto& p : scratch_cmd_)
      cmd_.push_back({p, std::vector(p.series.size(), MinMaxDecimator(per_bucket_))});
    running_.emplace(h_.scenario);
    // The airspace metrics need every frame (recordings/analysis/airspace_metrics.hpp); kept, as analyze
    // keeps them, only for scenarios with an airspace or traffic.
    keep_frames_ = !sc.airspace.empty() || !sc.traffic.empty();
    cues_on_ = sc.haptics.law != haptics::Law::kOff;
  }

  void frame(const recordings::Frame& f) override {
    running_->frame(f);
    if (keep_frames_) frames_.push_back(f);
    feed(scratch_flight_, flight_, f, &trainer::appendFlightFrame);
    feed(scratch_cmd_, cmd_, f, &trainer::appendCommandFrame);
    for (const auto& e : f.extra) {
      if (e.name.rfind("haptics.", 0) != 0 || e.name == trainer::haptic_fields::kLaw) continue;
      auto it = std::find(haptic_names_.begin(), haptic_names_.end(), e.name);
      if (it == haptic_names_.end()) {
        haptic_names_.push_back(e.name);
        haptic_.emplace_back(per_bucket_);
        it = haptic_names_.end() - 1;
      }
      haptic_[static_cast<std::size_t>(it - haptic_names_.begin())].add(f.t_s,
                                                                        e.value.value_or(std::nan("")));
    }
    if (cues_on_) {
      if (const auto c = trainer::recordedCue(f)) cues_.push_back({c->axes, c->intensity, c->saturated});
    }
    if (n_ % stride_ == 0) {
      path_.push_back({f.t_s, f.p_WB});
    }
    last_ = PathSample{f.t_s, f.p_WB};
    if (n_ == 0) t_first_ = f.t_s;
    t_last_ = f.t_s;
    ++n_;
  }
  void event(const recordings::Event& e) override {
    running_->event(e);
    events_.push_back(e);
  }
  void status(const std::string& s) override { status_ = s; }
  void summaryLeaves(const std::vector<recordings::FlatLeaf>& leaves) override { summary_leaves_ = leaves; }

  // After the read: the series' last buckets and their ranges.
  void finish() {
    if (last_ && (path_.empty() || path_.back().t_s != last_->t_s)) path_.push_back(*last_);
    for (auto* set : {&flight_, &cmd_}) {
      for (auto& d : *set) {
        for (std::size_t k = 0; k < d.series.size(); ++k) {
          d.series[k].finish();
          d.panel.series[k].y = d.series[k].y();
        }
      }
    }
    std::vector<avoidance::PlotPanel> panels;
    for (auto& d : flight_) panels.push_back(d.panel);
    trainer::fitFlightPanels(panels, h_.scenario);
    for (std::size_t i = 0; i < panels.size(); ++i) flight_[i].panel = panels[i];
    panels.clear();
    for (auto& d : cmd_) panels.push_back(d.panel);
    trainer::fitCommandPanels(panels, h_.scenario);
    for (std::size_t i = 0; i < panels.size(); ++i) cmd_[i].panel = panels[i];
    for (auto& h : haptic_) h.finish();
    summary_ = running_->summary(status_);
  }

  const ReportOptions& o_;
  recordings::Session h_;
  std::size_t expected_ = 0, per_bucket_ = 1, stride_ = 1, n_ = 0;
  std::vector<avoidance::PlotPanel> scratch_flight_, scratch_cmd_;
  std::vector<DecimatedPanel> flight_, cmd_;
  std::vector<std::string> haptic_names_;
  std::vector<MinMaxDecimator> haptic_;
  std::vector<haptics::CueSample> cues_;
  std::vector<PathSample> path_;
  std::optional<PathSample> last_;
  double t_first_ = 0.0, t_last_ = 0.0;
  std::optional<recordings::RunningSummary> running_;
  bool keep_frames_ = false, cues_on_ = false;
  std::vector<recordings::Frame> frames_;
  std::vector<recordings::Event> events_;
  std::string status_ = "completed";
  std::vector<recordings::FlatLeaf> summary_leaves_;
  recordings::Summary summary_;

 private:
  using Append = void (*)(std::vector<avoidance::PlotPanel>&, const recordings::Frame&);
  // The frame through flight_plot's own series selection, one value per series, then into the decimators.
  static void feed(std::vector<avoidance::PlotPanel>& scratch, std::vector<DecimatedPanel>& out,
                   const recordings::Frame& f, Append append) {
    append(scratch, f);
    for (std::size_t p = 0; p < scratch.size(); ++p) {
      for (std::size_t k = 0; k < scratch[p].series.size(); ++k) {
        auto& y = scratch[p].series[k].y;
        out[p].series[k].add(f.t_s, y.back());
        y.clear();
      }
    }
  }
};

Rgb rgbOf(const std::array<std::uint8_t, 3>& c) {
  return {c[0], c[1], c[2]};
}

const std::set<std::string>& keyEventTypes() {
  static const std::set<std::string> k = {
      recordings::events::kCollision, recordings::events::kGroundContact,  recordings::events::kSoiEnter,
      recordings::events::kGate,      recordings::events::kGateMissed,     recordings::events::kGeofence,
      recordings::events::kLosStart,  recordings::events::kPilotDisconnect};
  return k;
}

// Events as dotted lines on the time charts: all of them when few, else the key types (the timeline below
// shows every one).
std::vector<VMarker> eventMarkers(const std::vector<recordings::Event>& events) {
  std::vector<VMarker> out;
  const bool all = events.size() <= 40;
  for (const auto& e : events) {
    if (all || keyEventTypes().count(e.type)) out.push_back({e.t_s, e.type + " at t = " + num(e.t_s) + " s"});
  }
  return out;
}

std::string panelChart(const std::string& id, const DecimatedPanel& d, double t0, double t1,
                       const std::vector<VMarker>& markers, const std::string& marker_legend) {
  LineChart c;
  c.id = id;
  c.title = d.panel.title;
  c.x_label = "t [s]";
  c.y_label = d.panel.y_label;
  c.x_min = t0, c.x_max = t1;
  c.y_min = d.panel.y_min, c.y_max = d.panel.y_max;
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    const auto& ps = d.panel.series[k];
    c.series.push_back({ps.label, d.series[k].t(), d.series[k].y(), rgbOf(ps.rgb), ps.dashed});
  }
  for (const auto& g : d.panel.guides) c.guides.push_back({g.y, g.label});
  c.markers = markers;
  c.marker_legend = markers.empty() ? "" : marker_legend;
  return lineChartSvg(c, kWidth, 250);
}

// ---------------------------------------------------------------------------------------------------------
// The maps: the trajectory from above (x-y) and the side (x-z) over the city, airways, gates, geofences,
// obstacles and traffic routes, at equal scales (a metre is a metre).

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

std::string mapSvg(const SessionPass& s, bool side) {
  const auto& sc = s.h_.scenario;
  const int v = side ? 2 : 1;  // the vertical axis: z or y
  const auto vert = [&](const Eigen::Vector3d& p) { return p[v]; };
  Box2 b;
  for (const auto& p : s.path_) b.add(p.p_W.x(), vert(p.p_W));
  for (const auto& o : sc.obstacles) {
    b.add(o.center_W.x() - 0.5 * o.size_m.x(), o.center_W[v] - 0.5 * o.size_m[v]);
    b.add(o.center_W.x() + 0.5 * o.size_m.x(), o.center_W[v] + 0.5 * o.size_m[v]);
  }
  for (const auto& g : sc.airspace.gates) b.add(g.center_W.x(), g.center_W[v]);
  for (const auto& r : sc.airspace.route_W) b.add(r.x(), r[v]);
  for (const auto& p : sc.airspace.vertiports) b.add(p.center_W.x(), p.center_W[v]);
  if (side) b.add(b.valid() ? b.lo_x : 0.0, 0.0);  // the ground in view
  if (!b.valid()) b = {0.0, 1.0, 0.0, 1.0};
  // Padded; equal scales: the plot's height follows the vertical span, within [200, 620] px, and the shorter
  // span grows to keep a metre a metre.
  const double pad = 0.06 * std::max({b.hi_x - b.lo_x, b.hi_y - b.lo_y, 4.0});
  b.lo_x -= pad, b.hi_x += pad, b.hi_y += pad;
  b.lo_y -= side ? 0.0 : pad;
  if (side) b.lo_y = std::min(b.lo_y, -0.04 * (b.hi_y - b.lo_y));  // a strip of ground
  std::vector<LegendEntry> legend = {
      {"trajectory (colour: time, bar at right)", viridis(0.5), LegendEntry::kLine},
      {"start", Rgb{44, 160, 44}, LegendEntry::kMarker}};
  const auto buildings = trainer::cityBuildings(sc.city);
  const auto traffic = trainer::trafficPavs(sc);
  std::size_t n_impacts = 0;
  for (const auto& e : s.events_) n_impacts += e.impact ? 1 : 0;
  if (n_impacts)
    legend.push_back({"impact (" + std::to_string(n_impacts) + ")", Rgb{214, 39, 40}, LegendEntry::kMarker});
  if (!buildings.empty())
    legend.push_back({side ? "building (within 15 m of the path)" : "building (darker: taller)",
                      Rgb{120, 120, 120}, LegendEntry::kBox});
  if (!sc.obstacles.empty())
    legend.push_back({"obstacle (moving: at t = 0)", Rgb{150, 110, 60}, LegendEntry::kBox});
  if (!sc.airspace.airways.empty())
    legend.push_back({"airway corridor", Rgb{70, 130, 220}, LegendEntry::kBox});
  if (!sc.airspace.route_W.empty()) legend.push_back({"ideal route", Rgb{30, 30, 30}, LegendEntry::kDashed});
  if (!sc.airspace.gates.empty())
    legend.push_back({"gate (number: order)", Rgb{230, 120, 0}, LegendEntry::kLine});
  if (!sc.airspace.geofences.empty()) legend.push_back({"geofence", Rgb{200, 0, 0}, LegendEntry::kDashed});
  if (!traffic.empty()) legend.push_back({"traffic PAV route", Rgb{160, 60, 160}, LegendEntry::kDotted});
  if (!sc.airspace.vertiports.empty())
    legend.push_back({"vertiport (H: origin / destination)", Rgb{40, 40, 46}, LegendEntry::kBox});
  if (side) legend.push_back({"ground z = 0", Rgb{140, 110, 80}, LegendEntry::kBox});
  const int legend_h = layoutLegend(legend, kWidth, nullptr, kTitle);
  const double bar_w = 60;  // the colour bar at the right
  const double plot_w = kWidth - kLeft - kRight - bar_w;
  double plot_h = plot_w * (b.hi_y - b.lo_y) / (b.hi_x - b.lo_x);
  double exaggeration = 1.0;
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
  const int height = static_cast<int>(kTitle + legend_h + plot_h + kBottom);
  const Frame f{kLeft,
                kLeft + plot_w,
                static_cast<double>(kTitle + legend_h),
                kTitle + legend_h + plot_h,
                b.lo_x,
                b.hi_x,
                b.lo_y,
                b.hi_y};
  const std::string id = side ? "map-side" : "map-top";
  const std::string title =
      sc.name + ": trajectory from " + (side ? "the side (x-z)" : "above (x-y)") + ", " + s.summary_.outcome +
      ", assist " + (sc.assist ? "on" : "off") +
      (exaggeration > 1.05 ? ", heights stretched " + num(std::round(exaggeration * 10) / 10) + "x" : "");
  std::string o = open(id, title, kWidth, height);
  layoutLegend(legend, kWidth, &o, kTitle);
  o += "<defs><clipPath id=\"clip-" + id + "\"><rect x=\"" + num(f.x0) + "\" y=\"" + num(f.y0) +
       "\" width=\"" + num(f.x1 - f.x0) + "\" height=\"" + num(f.y1 - f.y0) + "\"/></clipPath></defs>";
  o += axes(f, "x [m] (world ENU, east)", side ? "z [m] (up)" : "y [m] (north)", true);
  o += "<g clip-path=\"url(#clip-" + id + ")\">";
  const auto P = [&](double x, double y) { return num(f.sx(x)) + "," + num(f.sy(y)); };
  const auto rect = [&](double ax, double bx, double ay, double by, const std::string& style) {
    const double x0 = f.sx(std::min(ax, bx)), x1 = f.sx(std::max(ax, bx));
    const double y0 = f.sy(std::max(ay, by)), y1 = f.sy(std::min(ay, by));
    return "<rect x=\"" + num(x0) + "\" y=\"" + num(y0) + "\" width=\"" + num(std::max(x1 - x0, 1.0)) +
           "\" height=\"" + num(std::max(y1 - y0, 1.0)) + "\" " + style + "/>";
  };
  if (side) {
    o += "<g data-series=\"ground\">" +
         rect(b.lo_x, b.hi_x, b.lo_y, 0.0, "fill=\"#8c6e50\" fill-opacity=\"0.35\"") + "</g>";
  }
  // Geofences, then airways (translucent), then buildings.
  if (!sc.airspace.geofences.empty()) {
    o += "<g data-series=\"geofences\" fill=\"#c80000\" fill-opacity=\"0.08\" stroke=\"#c80000\" "
         "stroke-dasharray=\"6 3\">";
    for (const auto& g : sc.airspace.geofences) {
      if (side) {
        double lo = 1e300, hi = -1e300;
        for (const auto& q : g.polygon_W) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
        o += rect(lo, hi, g.floor_m, std::min(g.ceiling_m, b.hi_y + 1.0), "");
      } else {
        std::string pts;
        for (const auto& q : g.polygon_W) pts += P(q.x(), q.y()) + " ";
        o += "<polygon points=\"" + pts + "\"><title>geofence " + esc(g.name) + "</title></polygon>";
      }
    }
    o += "</g>";
  }
  if (!sc.airspace.airways.empty()) {
    o += "<g data-series=\"airways\">";
    const double scale = (f.x1 - f.x0) / (b.hi_x - b.lo_x);
    for (const auto& a : sc.airspace.airways) {
      if (side) {
        double lo = 1e300, hi = -1e300;
        for (const auto& q : a.polyline_W) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
        o += rect(lo, hi, a.floor_m, a.ceiling_m,
                  "fill=\"#4682dc\" fill-opacity=\"0.10\" stroke=\"#4682dc\" stroke-opacity=\"0.4\"");
      } else {
        std::string pts;
        for (const auto& q : a.polyline_W) pts += P(q.x(), q.y()) + " ";
        o += "<polyline points=\"" + pts +
             "\" fill=\"none\" stroke=\"#4682dc\" stroke-opacity=\"0.18\" stroke-width=\"" +
             num(2 * a.half_width_m * scale) + "\"><title>airway " + esc(a.name) + "</title></polyline>";
        o += "<polyline points=\"" + pts +
             "\" fill=\"none\" stroke=\"#4682dc\" stroke-opacity=\"0.6\" stroke-dasharray=\"8 6\"/>";
      }
    }
    o += "</g>";
  }
  if (!buildings.empty()) {
    // Only what is in view; from the side, only buildings within 15 m (horizontally) of some point of the
    // path: the rest of the city would hide it.
    const auto nearPath = [&](const recordings::BuildingSpec& bl) {
      for (const auto& p : s.path_) {
        const double dx = std::max(std::abs(p.p_W.x() - bl.center_W.x()) - 0.5 * bl.size_m.x(), 0.0);
        const double dy = std::max(std::abs(p.p_W.y() - bl.center_W.y()) - 0.5 * bl.size_m.y(), 0.0);
        if (dx * dx + dy * dy <= 15.0 * 15.0) return true;
      }
      return false;
    };
    double top_max = 1.0;
    for (const auto& bl : buildings) top_max = std::max(top_max, bl.top_m);
    o += "<g data-series=\"buildings\" stroke=\"#666\" stroke-width=\"0.5\">";
    for (const auto& bl : buildings) {
      const double ax = bl.center_W.x() - 0.5 * bl.size_m.x(), bx = bl.center_W.x() + 0.5 * bl.size_m.x();
      const double ay = bl.center_W.y() - 0.5 * bl.size_m.y(), by = bl.center_W.y() + 0.5 * bl.size_m.y();
      if (side) {
        if (!b.intersects(ax, bx, bl.base_m, bl.top_m) || !nearPath(bl)) continue;
        o += rect(ax, bx, bl.base_m, bl.top_m, "fill=\"#888\" fill-opacity=\"0.35\"");
      } else {
        if (!b.intersects(ax, bx, ay, by)) continue;
        const int grey = static_cast<int>(std::lround(215 - 120 * std::clamp(bl.top_m / top_max, 0.0, 1.0)));
        char fill[16];
        std::snprintf(fill, sizeof fill, "#%02x%02x%02x", grey, grey, grey);
        if (bl.prism()) {  // over a footprint polygon: its outline
          std::string pts;
          for (const auto& q : bl.footprint_W) pts += P(q.x(), q.y()) + " ";
          o += "<polygon points=\"" + pts + "\" fill=\"" + fill + "\"/>";
          continue;
        }
        o += rect(ax, bx, ay, by, std::string("fill=\"") + fill + "\"");
      }
    }
    o += "</g>";
  }
  if (!sc.obstacles.empty()) {
    o += "<g data-series=\"obstacles\" fill=\"#966e3c\" fill-opacity=\"0.55\" stroke=\"#5a4020\">";
    for (const auto& ob : sc.obstacles) {
      o += rect(ob.center_W.x() - 0.5 * ob.size_m.x(), ob.center_W.x() + 0.5 * ob.size_m.x(),
                ob.center_W[v] - 0.5 * ob.size_m[v], ob.center_W[v] + 0.5 * ob.size_m[v], "");
    }
    o += "</g>";
  }
  if (!traffic.empty()) {
    o += "<g data-series=\"traffic\" fill=\"none\" stroke=\"#a03ca0\" stroke-dasharray=\"2 3\" "
         "stroke-opacity=\"0.7\">";
    for (const auto& t : traffic) {
      std::string pts;
      if (recordings::hasTurns(t)) {  // the path it flies, its fly-by and fly-over arcs, every half second
        const auto path = recordings::trafficPath(t, "traffic");
        for (double at = path.t_begin_s;; at = std::min(at + 0.5, path.t_end_s)) {
          const Eigen::Vector3d p = recordings::pathAt(path, at).p_W;
          pts += P(p.x(), p[v]) + " ";
          if (at >= path.t_end_s) break;
        }
      } else {
        for (const auto& r : t.route) pts += P(r.p_W.x(), r.p_W[v]) + " ";
      }
      o += "<polyline points=\"" + pts + "\"><title>traffic PAV " + std::to_string(t.id) +
           "</title></polyline>";
    }
    o += "</g>";
  }
  if (!sc.airspace.route_W.empty()) {
    std::string pts;
    for (const auto& r : sc.airspace.route_W) pts += P(r.x(), r[v]) + " ";
    o += "<g data-series=\"route\"><polyline points=\"" + pts +
         "\" fill=\"none\" stroke=\"#1e1e1e\" stroke-dasharray=\"6 4\" stroke-width=\"1\"/></g>";
  }
  if (!sc.airspace.gates.empty()) {
    o += "<g data-series=\"gates\" stroke=\"#e67800\" stroke-width=\"3\" fill=\"#e67800\" font-size=\"11\">";
    for (const auto& g : sc.airspace.gates) {
      const double h = g.heading_deg * kPi / 180.0;
      const Eigen::Vector2d across(std::cos(h), -std::sin(h));  // perpendicular to the heading (sin h, cos h)
      const Eigen::Vector2d a = g.center_W.head<2>() - 0.5 * g.size_m.x() * across,
                            c = g.center_W.head<2>() + 0.5 * g.size_m.x() * across;
      if (side) {
        o += rect(std::min(a.x(), c.x()), std::max(a.x(), c.x()), g.center_W.z() - 0.5 * g.size_m.y(),
                  g.center_W.z() + 0.5 * g.size_m.y(), "fill-opacity=\"0.3\" stroke-width=\"2\"");
      } else {
        o += "<line x1=\"" + num(f.sx(a.x())) + "\" y1=\"" + num(f.sy(a.y())) + "\" x2=\"" +
             num(f.sx(c.x())) + "\" y2=\"" + num(f.sy(c.y())) + "\"/>";
      }
      o += "<text x=\"" + num(f.sx(g.center_W.x()) + 5) + "\" y=\"" + num(f.sy(g.center_W[v]) - 6) +
           "\" stroke=\"none\">" + std::to_string(g.order) + "</text>";
    }
    o += "</g>";
  }
  if (!sc.airspace.vertiports.empty()) {
    o += "<g data-series=\"vertiports\" font-size=\"11\">";
    for (const auto& p : sc.airspace.vertiports) {
      const double h = p.heading_deg * kPi / 180.0;
      const Eigen::Vector2d along(std::sin(h), std::cos(h)), across(along.y(), -along.x());
      const Eigen::Vector2d c = p.center_W.head<2>();
      const double hl = 0.5 * p.size_m.x(), hw = 0.5 * p.size_m.y();
      const std::string mark = p.name == sc.airspace.origin        ? " (origin)"
                               : p.name == sc.airspace.destination ? " (destination)"
                                                                   : "";
      if (side) {
        const double ext = std::abs(along.x()) * hl + std::abs(across.x()) * hw;
        o += rect(c.x() - ext, c.x() + ext, p.center_W.z() - 0.3, p.center_W.z(),
                  "fill=\"#28282e\" stroke=\"#ffffff\"");
      } else {
        std::string pts;
        for (const auto& [u, w] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
          const Eigen::Vector2d q = c + u * hl * along + w * hw * across;
          pts += num(f.sx(q.x())) + "," + num(f.sy(q.y())) + " ";
        }
        o += "<polygon points=\"" + pts + "\" fill=\"#28282e\" stroke=\"#ffffff\" stroke-width=\"1.5\"/>";
      }
      o += "<text x=\"" + num(f.sx(c.x()) - 4) + "\" y=\"" + num(f.sy(side ? p.center_W.z() : c.y()) + 4) +
           "\" fill=\"" + std::string(p.name == sc.airspace.destination ? "#e67800" : "#ffffff") +
           "\" font-weight=\"bold\">H<title>vertiport " + esc(p.name + mark) + "</title></text>";
    }
    o += "</g>";
  }
  // The trajectory in about 64 pieces, each coloured by its time.
  const double t0 = s.path_.empty() ? 0.0 : s.path_.front().t_s,
               t1 = s.path_.empty() ? 1.0 : s.path_.back().t_s;
  o += "<g data-series=\"trajectory\" fill=\"none\" stroke-width=\"2.2\" stroke-linejoin=\"round\">";
  const std::size_t pieces = 64, per = std::max<std::size_t>(1, (s.path_.size() + pieces - 1) / pieces);
  for (std::size_t i = 0; i + 1 < s.path_.size(); i += per) {
    std::string pts;
    const std::size_t end = std::min(i + per, s.path_.size() - 1);
    for (std::size_t k = i; k <= end; ++k) pts += P(s.path_[k].p_W.x(), vert(s.path_[k].p_W)) + " ";
    const double tm = 0.5 * (s.path_[i].t_s + s.path_[end].t_s);
    o += "<polyline points=\"" + pts + "\" stroke=\"" + hex(viridis((tm - t0) / std::max(t1 - t0, 1e-9))) +
         "\"/>";
  }
  o += "</g>";
  if (!s.path_.empty()) {
    o += "<g data-series=\"start\"><circle cx=\"" + num(f.sx(s.path_.front().p_W.x())) + "\" cy=\"" +
         num(f.sy(vert(s.path_.front().p_W))) +
         "\" r=\"5\" fill=\"#2ca02c\" stroke=\"#fff\"><title>start</title></circle></g>";
  }
  if (n_impacts) {
    o += "<g data-series=\"impacts\" stroke=\"#d62728\" stroke-width=\"2.5\">";
    for (const auto& e : s.events_) {
      if (!e.impact) continue;
      const double x = f.sx(e.impact->p_W.x()), y = f.sy(vert(e.impact->p_W));
      o += "<path d=\"M" + num(x - 5) + " " + num(y - 5) + "L" + num(x + 5) + " " + num(y + 5) + "M" +
           num(x - 5) + " " + num(y + 5) + "L" + num(x + 5) + " " + num(y - 5) + "\"><title>" + esc(e.type) +
           " at t = " + num(e.t_s) + " s, " + num(e.impact->speed_mps) + " m/s</title></path>";
    }
    o += "</g>";
  }
  o += "</g>";
  // The colour bar: t from the first to the last frame.
  const double bx = f.x1 + 18, bw = 14;
  o += "<defs><linearGradient id=\"tbar-" + id + "\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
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
  o += "<text x=\"" + num(bx - 2) + "\" y=\"" + num(f.y0 - 6) + "\" font-size=\"11\">t [s]</text></g>";
  return o + "</svg>";
}

// ---------------------------------------------------------------------------------------------------------

std::string factsTable(const SessionPass& s, const std::string& path) {
  const auto& h = s.h_;
  const auto& sc = h.scenario;
  Table t;
  const auto row = [&](const std::string& k, const std::string& v) { t.rows.push_back({esc(k), esc(v)}); };
  row("file", path);
  row("scenario", sc.name + (h.scenario_path.empty() ? "" : " (" + h.scenario_path + ")"));
  if (!sc.description.empty()) row("description", sc.description);
  row("status", s.status_);
  row("pilot", h.pilot + (h.pilot_script_path.empty() ? "" : " (" + h.pilot_script_path + ")"));
  if (!h.participant.empty()) row("participant", h.participant);
  if (!h.condition.empty()) row("condition", h.condition);
  row("assist", sc.assist ? "on" : "off");
  row("haptic cue law", h.haptics);
  row("sensor", h.sensor);
  row("seed", std::to_string(sc.seed));
  row("duration", num(s.n_ ? s.t_last_ : 0.0) + " s simulated (" + std::to_string(s.n_) + " frames at " +
                      std::to_string(sc.control_hz) + " Hz)");
  if (!h.overrides.empty()) {
    std::string o;
    for (const auto& x : h.overrides) o += (o.empty() ? "" : ", ") + x;
    row("overrides (" + h.what_if + ")", o);
  }
  if (!h.replay_of.empty()) row("replay of", h.replay_of);
  row("recorded", h.created_utc + " by pavtrainer " + h.software_version + " (" + h.software_commit + ")");
  return tableHtml(t);
}

std::string summaryTable(const recordings::Summary& su) {
  Table t{{"quantity", "value"}, {}, ""};
  const auto row = [&](const std::string& k, const std::string& v) { t.rows.push_back({esc(k), esc(v)}); };
  t.rows.push_back({"outcome", "<span class=\"" + esc(su.outcome) + "\">" + esc(su.outcome) + "</span>"});
  row("status", su.status);
  row("duration", num(su.duration_s) + " s");
  row("collisions (obstacles)", std::to_string(su.collisions));
  row("ground contacts", std::to_string(su.ground_contacts));
  row("fastest impact", opt(su.max_impact_speed_mps, "m/s"));
  row("in contact at the end", yesNo(su.in_contact_at_end));
  row("closest: hull to obstacle surface", opt(su.min_clearance_m, "m"));
  row("closest: centre to nearest sensed point", opt(su.min_closest_point_m, "m"));
  if (su.stop) {
    row("slowest point in the SOI", "t = " + num(su.stop->t_s) + " s, " + num(su.stop->speed_mps) +
                                        " m/s forward, " + num(su.stop->clearance_m) + " m clearance" +
                                        (su.stop->stopped ? " (stopped)" : "") +
                                        (su.stop->in_contact ? " (in contact)" : ""));
  }
  row("passed the obstacles", yesNo(su.passed_obstacles));
  row("climbed over", yesNo(su.climbed_over));
  row("max altitude", num(su.max_altitude_m) + " m");
  row("final position", "(" + num(su.final_position_W.x()) + ", " + num(su.final_position_W.y()) + ", " +
                            num(su.final_position_W.z()) + ") m");
  return tableHtml(t);
}

std::string metricsTable(const recordings::Metrics& m) {
  Table t{{"metric", "value", "unit"}, {}, ""};
  for (const auto& d : recordings::metricDefs()) {
    const auto v = d.get(m);
    t.rows.push_back({esc(d.name), v && std::isfinite(*v) ? num(*v) : "n/a", esc(d.unit)});
  }
  return tableHtml(t);
}

std::string airspaceTable(const recordings::AirspaceMetrics& a) {
  Table t{{"airspace metric", "value"}, {}, ""};
  const auto row = [&](const std::string& k, const std::string& v) { t.rows.push_back({esc(k), esc(v)}); };
  row("gates passed / in order / missed / of",
      std::to_string(a.gates_passed) + " / " + std::to_string(a.gates_in_order) + " / " +
          std::to_string(a.gates_missed) + " / " + std::to_string(a.gates));
  row("airway deviation RMS / max",
      opt(a.airway_deviation_rms_m, "m") + " / " + opt(a.airway_deviation_max_m, "m"));
  row("time outside the airway",
      num(a.time_outside_airway_s) + " s (" + std::to_string(a.airway_exits) + " exits)");
  row("wrong-way / speeding episodes",
      std::to_string(a.wrong_way_episodes) + " / " + std::to_string(a.speeding_episodes));
  row("geofence violations", std::to_string(a.geofence_violations) + " (" + num(a.geofence_time_s) + " s, " +
                                 num(a.geofence_max_depth_m) + " m deep)");
  row("route flown / ideal", opt(a.route_flown_m, "m") + " / " + opt(a.route_ideal_m, "m") + " (efficiency " +
                                 opt(a.route_efficiency) + ")");
  row("route time / ideal", opt(a.route_time_s, "s") + " / " + opt(a.route_ideal_time_s, "s"));
  row("losses of separation", std::to_string(a.los_count) + " (" + num(a.los_time_s) + " s, min " +
                                  opt(a.min_traffic_separation_m, "m") + ", max intrusion " +
                                  opt(a.max_intrusion) + ")");
  row("conflicts predicted", std::to_string(a.conflicts));
  return tableHtml(t);
}

std::string leavesTable(const std::vector<recordings::FlatLeaf>& leaves, const std::string& prefix) {
  Table t{{"field", "value"}, {}, ""};
  for (const auto& l : leaves) {
    if (l.path.rfind(prefix, 0) != 0) continue;
    std::string key = l.path.substr(prefix.size());
    if (!key.empty() && key[0] == '.') key.erase(0, 1);
    std::string v = esc(l.value);
    if (!l.string && (l.value == "true" || l.value == "false"))
      v = "<span class=\"" + std::string(l.value == "true" ? "SAFE" : "CRASH") + "\">" + v + "</span>";
    t.rows.push_back({esc(key.empty() ? prefix : key), v});
  }
  return tableHtml(t);
}

}  // namespace

std::string sessionReportHtml(const std::string& path, const ReportOptions& options) {
  SessionPass s(options);
  recordings::readSession(path, s);
  s.finish();
  const auto& sc = s.h_.scenario;
  const double t0 = s.n_ ? s.t_first_ : 0.0, t1 = s.n_ && s.t_last_ > t0 ? s.t_last_ : t0 + 1.0;
  std::string html = pageHead("PAV Trainer: " + sc.name);
  html += "<h1>" + esc(sc.name) + ": <span class=\"" + esc(s.summary_.outcome) + "\">" +
          esc(s.summary_.outcome) + "</span></h1>\n";
  html += factsTable(s, path);

  html += "<h2 id=\"trajectory\">Trajectory</h2>\n" + mapSvg(s, false) + "\n" + mapSvg(s, true) + "\n";

  const auto markers = eventMarkers(s.events_);
  const std::string marker_legend =
      markers.size() == s.events_.size() ? "event (timeline below)" : "key event (all: timeline below)";
  html += "<h2 id=\"forces\">Forces and control inputs (as the paper's Figures 7&ndash;9)</h2>\n";
  html += "<p class=\"note\">" + esc(trainer::flightTitle(s.h_)) +
          ". Solid: the assist's correction; dashed: the pilot's command.</p>\n";
  static const char* kFlightIds[] = {"force", "attitude", "thrust", "distance", "lateral", "forward"};
  for (std::size_t i = 0; i < s.flight_.size(); ++i)
    html +=
        panelChart(std::string("flight-") + kFlightIds[i % 6], s.flight_[i], t0, t1, markers, marker_legend) +
        "\n";
  html += "<h2 id=\"commands\">Commands: pilot, assist and total</h2>\n";
  static const char* kCmdIds[] = {"roll", "pitch", "thrust"};
  for (std::size_t i = 0; i < s.cmd_.size(); ++i)
    html += panelChart(std::string("commands-") + kCmdIds[i % 3], s.cmd_[i], t0, t1, markers, marker_legend) +
            "\n";

  if (!s.haptic_names_.empty()) {
    html += "<h2 id=\"haptics\">Haptic cue (" + esc(s.h_.haptics) + " law)</h2>\n";
    // The fields by what they measure (one chart each, so every axis has one unit); a group whose values
    // are all zero (a law's unused outputs: stiffness under the force law) is named, not drawn.
    struct Group {
      const char* id;
      const char* prefix;  // of the name after "haptics."; "" for anything the others do not take
      const char* title;
      const char* y_label;
    };
    static constexpr Group kGroups[] = {
        {"haptics-cue", "cue_", "the cue on the stick per axis (haptics.cue_*)", "cue [full scale]"},
        {"haptics-stiffness", "stiffness_", "the extra spring stiffness per axis (haptics.stiffness_*)",
         "stiffness [full scale]"},
        {"haptics-intensity", "", "intensity, vibration, saturation (haptics.*)", "[0, 1]"},
        {"haptics-ttc", "ttc", "time to collision the cue saw (haptics.ttc)", "ttc [s]"},
        {"haptics-potential", "potential", "the field's potential the cue saw (haptics.potential)",
         "potential [field units]"}};
    const auto groupOf = [&](const std::string& field) {
      for (std::size_t g = 0; g < std::size(kGroups); ++g)
        if (*kGroups[g].prefix && field.rfind(kGroups[g].prefix, 0) == 0) return g;
      return std::size_t{2};
    };
    std::vector<std::string> all_zero;
    for (std::size_t g = 0; g < std::size(kGroups); ++g) {
      LineChart c;
      c.id = kGroups[g].id;
      c.title = kGroups[g].title;
      c.x_label = "t [s]";
      c.y_label = kGroups[g].y_label;
      c.x_min = t0, c.x_max = t1;
      bool nonzero = false;
      for (std::size_t k = 0; k < s.haptic_names_.size(); ++k) {
        const std::string field = s.haptic_names_[k].substr(8);
        if (groupOf(field) != g) continue;
        const auto& y = s.haptic_[k].y();
        nonzero =
            nonzero || std::any_of(y.begin(), y.end(), [](double v) { return std::isfinite(v) && v != 0; });
        c.series.push_back({field, s.haptic_[k].t(), y, paletteColour(c.series.size()), false});
      }
      if (c.series.empty()) continue;
      if (!nonzero) {
        for (const auto& ser : c.series) all_zero.push_back(ser.label);
        continue;
      }
      c.markers = markers;
      c.marker_legend = markers.empty() ? "" : marker_legend;
      html += lineChartSvg(c, kWidth, 240) + "\n";
    }
    if (!all_zero.empty()) {
      std::string names;
      for (const auto& n : all_zero) names += (names.empty() ? "" : ", ") + n;
      html += "<p class=\"note\">Zero (or null) throughout, not drawn: " + esc(names) + ".</p>\n";
    }
    if (!s.cues_.empty()) {
      const auto st = haptics::cueStatistics(s.cues_, 1.0 / sc.control_hz);
      Table t{{"cue statistic", "roll", "pitch", "throttle"}, {}, ""};
      t.rows.push_back(
          {"mean |cue| [full scale]", num(st.mean_abs[0]), num(st.mean_abs[1]), num(st.mean_abs[2])});
      t.rows.push_back(
          {"max |cue| [full scale]", num(st.max_abs[0]), num(st.max_abs[1]), num(st.max_abs[2])});
      t.rows.push_back({"sign reversals", std::to_string(st.sign_reversals[0]),
                        std::to_string(st.sign_reversals[1]), std::to_string(st.sign_reversals[2])});
      html += tableHtml(t);
      html += "<p class=\"note\">intensity: mean " + num(st.mean_intensity) + ", max " +
              num(st.max_intensity) + "; active " + num(st.time_active_s) + " s, saturated " +
              num(st.time_saturated_s) + " s.</p>\n";
    }
  }

  html += "<h2 id=\"events\">Events</h2>\n";
  std::vector<TimelineRow> rows;
  for (const auto& e : s.events_) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const TimelineRow& r) { return r.type == e.type; });
    if (it == rows.end()) {
      rows.push_back({e.type, paletteColour(rows.size()), {}});
      it = rows.end() - 1;
    }
    it->events.push_back({e.t_s, e.detail});
  }
  if (rows.empty()) {
    html += "<p class=\"note\">No events.</p>\n";
  } else {
    html += timelineSvg("events", "events over time (" + std::to_string(s.events_.size()) + ")", rows, t0, t1,
                        kWidth) +
            "\n";
    Table t{{"t [s]", "type", "detail"}, {}, ""};
    for (std::size_t i = 0; i < s.events_.size() && i < options.listed_events; ++i) {
      const auto& e = s.events_[i];
      t.rows.push_back({num(e.t_s), esc(e.type), esc(e.detail)});
    }
    html += tableHtml(t);
    if (s.events_.size() > options.listed_events)
      html += "<p class=\"note\">" + std::to_string(s.events_.size() - options.listed_events) +
              " more events are drawn on the timeline, not listed.</p>\n";
  }

  html += "<h2 id=\"metrics\">Outcome and metrics</h2>\n<div class=\"grid\"><div>" +
          summaryTable(s.summary_) + "</div><div>" + metricsTable(s.summary_.metrics) + "</div>";
  if (s.keep_frames_) {
    const auto a = recordings::computeAirspaceMetrics(sc, s.frames_, s.events_);
    if (a.has_airspace) html += "<div>" + airspaceTable(a) + "</div>";
  }
  html +=
      "</div>\n<p class=\"note\">Recomputed from the frames and events as analyze does "
      "(docs/metrics.md).</p>\n";

  const bool lesson = std::any_of(s.summary_leaves_.begin(), s.summary_leaves_.end(), [](const auto& l) {
    return l.path == "lesson" || l.path.rfind("lesson.", 0) == 0 || l.path.rfind("lesson[", 0) == 0;
  });
  if (lesson) html += "<h2 id=\"lesson\">Lesson result</h2>\n" + leavesTable(s.summary_leaves_, "lesson");

  html += pageFoot("Time series: " + std::to_string(s.n_) +
                   " frames drawn as the minimum and maximum of each bucket of " +
                   std::to_string(s.per_bucket_) + " frames; trajectory: every " + std::to_string(s.stride_) +
                   " frame(s) and the last (" + std::to_string(s.path_.size()) + " points).");
  return html;
}

// ---------------------------------------------------------------------------------------------------------
// A folder.

namespace {

std::string peek(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string buf(64 * 1024, '\0');
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

// The 95 % interval of a mean: mean +- t(0.975, n - 1) sd / sqrt(n).
ErrorPoint meanPoint(const std::string& condition, std::optional<double> mean, std::optional<double> sd,
                     std::size_t n) {
  ErrorPoint p{condition, mean.value_or(std::nan("")), 0, 0, "n = " + std::to_string(n)};
  p.lo = p.hi = p.value;
  if (sd && n >= 2 && std::isfinite(*sd)) {
    const double h = recordings::studentT975(n - 1) * *sd / std::sqrt(static_cast<double>(n));
    p.lo = p.value - h, p.hi = p.value + h;
  }
  return p;
}

struct FolderSession {
  recordings::AnalyzedSession a;
  std::string scenario, outcome;
  recordings::Summary summary;
  std::optional<recordings::LessonResult> lesson;
};

std::optional<double> column(const recordings::AnalyzedSession& a, const std::string& name) {
  return recordings::analysisColumnValue(recordings::analysisColumnIndex(name), a);
}

// The within-subject comparison (docs/report.md): per metric, each condition against the experiment's first
// (recordings::withinSubject: per participant the mean of each condition, the paired differences' mean with
// its t interval, d_z, Holm-adjusted p), one chart per metric with a point per contrast; then the table, and
// the sensitivity warnings (metrics that cannot differ here).
std::string pairedSection(const std::vector<recordings::AnalyzedSession>& analyzed,
                          const std::vector<std::string>& order) {
  const auto paired = recordings::withinSubject(analyzed, order);
  const auto warnings = recordings::sensitivityCheck(analyzed);
  std::string html;
  // A chart per metric that varies (a constant one is named in the warnings below instead).
  std::set<std::string> constant;
  for (const auto& w : warnings)
    if (w.kind == "constant") constant.insert(w.metric);
  std::vector<std::string> metrics;
  for (const auto& r : paired)
    if (r.n >= 2 && r.ci_low && !constant.count(r.metric) &&
        std::find(metrics.begin(), metrics.end(), r.metric) == metrics.end())
      metrics.push_back(r.metric);
  if (metrics.empty() && warnings.empty()) return "";
  html += "<h2 id=\"paired\">Within-subject comparison: paired differences</h2>\n";
  if (!paired.empty()) {
    html +=
        "<p class=\"note\">Each point: the mean over the participants of (their mean in B) &minus; (their "
        "mean in A), A = <b>" +
        esc(paired.front().condition_a) +
        "</b>; the bar: its 95 % t interval (n &minus; 1 df, n participants with both). 0 inside the bar: "
        "no difference shown. d<sub>z</sub> = mean / sd of the differences; p: paired t, two-sided, "
        "Holm-adjusted over the contrasts of each metric.</p>\n";
  }
  const auto pnum = [](const std::optional<double>& v) {
    if (!v) return std::string("&ndash;");
    char b[32];
    std::snprintf(b, sizeof b, *v < 0.001 ? "%.1e" : "%.4f", *v);
    return std::string(b);
  };
  html += "<div class=\"grid\">";
  for (const auto& m : metrics) {
    ErrorBarChart c;
    c.id = "paired-" + m;
    c.title = m + ": B \u2212 A";
    c.x_label = "contrast B \u2212 A";
    ErrorSeries ser{"mean paired difference \u00b1 95 % CI", paletteColour(1), {}};
    for (const auto& r : paired) {
      if (r.metric != m || !r.mean_diff) continue;
      c.y_label = "difference [" + r.unit + "]";
      const std::string label = r.condition_b + " \u2212 " + r.condition_a;
      c.categories.push_back(label);
      ErrorPoint p{label, *r.mean_diff, r.ci_low.value_or(*r.mean_diff), r.ci_high.value_or(*r.mean_diff),
                   "n = " + std::to_string(r.n)};
      ser.points.push_back(p);
    }
    c.series.push_back(std::move(ser));
    html += errorBarChartSvg(c, 492, 270);
  }
  html += "</div>\n";
  Table t{{"metric", "unit", "B", "A", "n", "mean B \u2212 A", "95 % CI", "d_z", "p", "p (Holm)"}, {}, ""};
  for (const auto& r : paired) {
    if (r.n < 2 || !r.mean_diff) continue;
    t.rows.push_back({esc(r.metric), esc(r.unit), esc(r.condition_b), esc(r.condition_a), std::to_string(r.n),
                      num(*r.mean_diff),
                      r.ci_low ? "[" + num(*r.ci_low) + ", " + num(*r.ci_high) + "]" : "&ndash;",
                      r.d_z ? num(*r.d_z) : "&ndash;", pnum(r.p), pnum(r.p_holm)});
  }
  if (!t.rows.empty()) html += tableHtml(t);
  if (!warnings.empty()) {
    html +=
        "<div id=\"sensitivity\" class=\"warning\"><p><b>Sensitivity:</b> these metrics cannot show a "
        "difference between the conditions here (a floor or ceiling effect):</p><ul>";
    for (const auto& w : warnings)
      html += "<li>" + esc(w.metric) + ": " + esc(w.kind) + " (" + esc(w.detail) + ")</li>";
    html += "</ul></div>\n";
  }
  return html;
}

// A batch's results folder (DIR/study.json): every cell's status, from its result file and the study index
// DIR/study.sqlite (docs/studies.md), so a study with failed, interrupted or never-run cells does not look
// complete. Empty when dir is no results folder.
std::string studyStatusSection(const fs::path& dir) {
  if (!recordings::isStudyFolder(dir.string())) return "";
  const auto f = recordings::readStudyFolder(dir.string());
  const bool safety = f.kind == "safety";
  std::map<std::int64_t, study::CellRow> rows;
  std::string index_note;
  std::error_code ec;
  const fs::path db = dir / "study.sqlite";
  if (fs::is_regular_file(db, ec)) {
    try {
      for (auto& r : study::StudyIndex::readCells(db.string())) rows[r.cell] = std::move(r);
    } catch (const std::exception& e) {
      index_note =
          std::string("the study index cannot be read (") + e.what() + "): statuses from the files only";
    }
  } else {
    index_note = "no study index (study.sqlite): statuses from the result files only";
  }
  std::size_t with_result = 0, failed = 0, running = 0, never = 0;
  Table t{{"cell", "status", "participant", "condition", "task", "result file", "error"}, {}, "cells"};
  for (std::size_t i = 0; i < f.cells; ++i) {
    char rel[64];
    std::snprintf(rel, sizeof rel, safety ? "safety/cell-%06zu.txt" : "sessions/cell-%06zu.json", i);
    const bool has = fs::is_regular_file(dir / rel, ec);
    const auto it = rows.find(static_cast<std::int64_t>(i));
    std::string status = it == rows.end() ? (has ? "done" : "never started") : it->second.status;
    if (status == "done" && !has) status = "done, result missing";
    if (has && status == "done") {
      ++with_result;
      continue;
    }
    if (has) ++with_result;
    if (status == "failed") ++failed;
    if (status == "running") ++running;
    if (status == "never started") ++never;
    if (t.rows.size() >= 200) continue;
    const study::CellRow empty;
    const auto& r = it == rows.end() ? empty : it->second;
    t.rows.push_back({std::to_string(i), "<span class=\"incomplete\">" + esc(status) + "</span>",
                      esc(r.participant), esc(r.condition), esc(r.lesson.empty() ? r.scenario : r.lesson),
                      has ? esc(rel) : "(none)", esc(r.error.substr(0, 200))});
  }
  const std::size_t missing = f.cells - with_result;
  std::string html = "<h2 id=\"study\">Study " + esc(f.name) + "</h2>\n<p>" + esc(f.kind) + ", " +
                     std::to_string(f.cells) + " cells, experiment hash " + esc(f.experiment_hash) + ": ";
  if (t.rows.empty()) {
    html +=
        "<span class=\"complete\" id=\"study-status\" data-missing=\"0\">complete</span>: every cell has "
        "its result" +
        std::string(index_note.empty() ? " and is done in the index" : "") + ".</p>\n";
  } else {
    html += "<span class=\"incomplete\" id=\"study-status\" data-missing=\"" + std::to_string(missing) +
            "\">INCOMPLETE</span>: " + std::to_string(with_result) + " of " + std::to_string(f.cells) +
            " cells have a result; " + std::to_string(failed) + " failed, " + std::to_string(running) +
            " running or interrupted, " + std::to_string(never) +
            " never started. The charts below are over the results there are.</p>\n";
    html += tableHtml(t);
    if (t.rows.size() >= 200) html += "<p class=\"note\">(the first 200 cells not done)</p>\n";
  }
  if (!index_note.empty()) html += "<p class=\"note\">" + esc(index_note) + "</p>\n";
  return html;
}

// Lesson sessions (fly --lesson, or an experiment's lessons): per condition, each lesson's pass rate (95 %
// Wilson interval) and points (mean, 95 % t interval), one series per lesson, and the table.
std::string lessonSection(const std::vector<FolderSession>& sessions) {
  std::vector<study::LessonOutcome> outcomes;
  for (const auto& s : sessions)
    if (s.lesson)
      outcomes.push_back({s.a.path, s.a.participant, s.a.condition, s.lesson->name, s.lesson->passed,
                          s.lesson->score, s.lesson->max_score});
  if (outcomes.empty()) return "";
  const auto stats = study::lessonStats(outcomes);
  std::vector<std::string> conditions, lessons;
  for (const auto& st : stats) {
    if (std::find(conditions.begin(), conditions.end(), st.condition) == conditions.end())
      conditions.push_back(st.condition);
    if (std::find(lessons.begin(), lessons.end(), st.lesson) == lessons.end()) lessons.push_back(st.lesson);
  }
  ErrorBarChart rate{"lesson-pass-rate",
                     "lesson pass rate per condition (95 % Wilson interval)",
                     "condition",
                     "passed [fraction of sessions]",
                     conditions,
                     {},
                     true};
  ErrorBarChart points{"lesson-points",
                       "lesson points per condition (mean, 95 % CI)",
                       "condition",
                       "points",
                       conditions,
                       {},
                       true};
  for (std::size_t j = 0; j < lessons.size(); ++j) {
    ErrorSeries r{lessons[j], paletteColour(j), {}}, p{lessons[j], paletteColour(j), {}};
    for (const auto& st : stats) {
      if (st.lesson != lessons[j]) continue;
      r.points.push_back({st.condition, st.pass_rate, st.pass_lo, st.pass_hi,
                          std::to_string(st.passed) + "/" + std::to_string(st.n)});
      p.points.push_back(meanPoint(st.condition, st.score_mean, st.score_sd, st.n));
    }
    rate.series.push_back(std::move(r));
    points.series.push_back(std::move(p));
  }
  std::string html = "<h2 id=\"lessons\">Lessons</h2>\n<div class=\"grid\">" +
                     errorBarChartSvg(rate, 492, 270) + errorBarChartSvg(points, 492, 270) + "</div>\n";
  Table t{{"condition", "lesson", "n", "passed", "pass rate", "95 % CI", "points (mean)", "sd", "of"},
          {},
          "lessons"};
  for (const auto& st : stats)
    t.rows.push_back({esc(st.condition), esc(st.lesson), std::to_string(st.n), std::to_string(st.passed),
                      num(st.pass_rate), "[" + num(st.pass_lo) + ", " + num(st.pass_hi) + "]",
                      num(st.score_mean), st.score_sd ? num(*st.score_sd) : "", num(st.max_score)});
  return html + tableHtml(t);
}

std::string safetySection(const fs::path& file, const std::string& rel,
                          const std::vector<recordings::FlatLeaf>& leaves, std::size_t index) {
  // stats[i].key -> value
  std::map<std::size_t, std::map<std::string, std::string>> stats;
  std::string count, seed;
  for (const auto& l : leaves) {
    if (l.path == "count") count = l.value;
    if (l.path == "seed") seed = l.value;
    if (l.path.rfind("stats[", 0) != 0) continue;
    const auto close = l.path.find(']');
    if (close == std::string::npos || close + 2 > l.path.size()) continue;
    const std::size_t i = std::stoul(l.path.substr(6, close - 6));
    stats[i][l.path.substr(close + 2)] = l.value;
  }
  if (stats.empty())
    throw ConfigError(file.string(), "stats", "(missing)", "a safety suite output needs its stats");
  std::string html = "<h3>" + esc(rel) + " (" + esc(count) + " encounters, seed " + esc(seed) + ")</h3>\n";
  std::vector<std::string> families, conditions;
  for (const auto& [i, row] : stats) {
    const auto f = row.count("family") ? row.at("family") : "",
               c = row.count("condition") ? row.at("condition") : "";
    if (std::find(families.begin(), families.end(), f) == families.end()) families.push_back(f);
    if (std::find(conditions.begin(), conditions.end(), c) == conditions.end()) conditions.push_back(c);
  }
  ErrorBarChart chart;
  chart.id = "safety-collision-rate-" + std::to_string(index);
  chart.title = "collision rate per encounter family (95 % Wilson interval)";
  chart.x_label = "encounter family";
  chart.y_label = "collision rate [fraction of encounters]";
  chart.categories = families;
  const auto get = [](const std::map<std::string, std::string>& r, const std::string& k) {
    const auto it = r.find(k);
    if (it == r.end()) return std::nan("");
    try {
      return std::stod(it->second);
    } catch (...) {
      return std::nan("");
    }
  };
  for (std::size_t j = 0; j < conditions.size(); ++j) {
    ErrorSeries ser{conditions[j], paletteColour(j), {}};
    for (const auto& [i, row] : stats) {
      if (!row.count("condition") || row.at("condition") != conditions[j]) continue;
      ser.points.push_back({row.count("family") ? row.at("family") : "", get(row, "collision_rate"),
                            get(row, "collision_ci[0]"), get(row, "collision_ci[1]"), ""});
    }
    chart.series.push_back(std::move(ser));
  }
  html += errorBarChartSvg(chart, kWidth, 320) + "\n";
  static const std::pair<const char*, const char*> kCols[] = {{"family", "family"},
                                                              {"condition", "condition"},
                                                              {"n", "n"},
                                                              {"collided", "collided"},
                                                              {"collision_rate", "collision rate"},
                                                              {"", "95 % CI"},
                                                              {"contacts_mean", "contacts / enc."},
                                                              {"clearance_median_m", "closest median [m]"},
                                                              {"clearance_min_m", "closest min [m]"},
                                                              {"standoff_median_m", "stand-off median [m]"},
                                                              {"reversals_mean", "force reversals / enc."},
                                                              {"bounces_mean", "bounces / enc."},
                                                              {"reached_rate", "target reached"},
                                                              {"time_ratio_median", "time / straight path"}};
  Table t;
  t.cls = "safety";
  for (const auto& c : kCols) t.head.push_back(c.second);
  for (const auto& [i, row] : stats) {
    std::vector<std::string> cells;
    for (const auto& c : kCols) {
      if (!*c.first) {
        cells.push_back("[" + num(get(row, "collision_ci[0]")) + ", " + num(get(row, "collision_ci[1]")) +
                        "]");
        continue;
      }
      const auto it = row.find(c.first);
      if (it == row.end() || it->second == "null") {
        cells.push_back("");
        continue;
      }
      const double v = get(row, c.first);
      cells.push_back(std::isfinite(v) ? num(v) : esc(it->second));
    }
    t.rows.push_back(cells);
  }
  return html + tableHtml(t);
}

// A batch's safety suite (docs/studies.md): DIR/study.json of kind "safety" and DIR/safety/cell-NNNNNN.txt,
// each line 2 a suite result line. Summarised by the suite's own code, as `pavtrainer safety` does, then read
// like a
// --json output. Empty when dir is no such folder.
std::vector<recordings::FlatLeaf> studySafety(const fs::path& dir) {
  std::error_code ec;
  const fs::path study = dir / "study.json";
  if (!fs::is_regular_file(study, ec) || !fs::is_directory(dir / "safety", ec)) return {};
  std::string kind, mode = "both", count = "0", seed = "0";
  bool ablation = false, is_study = false;
  for (const auto& l : recordings::flattenJsonFile(study.string())) {
    if (l.path == "format") is_study = l.value == "pavtrainer-study";
    if (l.path == "kind") kind = l.value;
    if (l.path == "experiment.mode") mode = l.value;
    if (l.path == "experiment.ablation") ablation = l.value == "true";
    if (l.path == "experiment.count") count = l.value;
    if (l.path == "experiment.seed") seed = l.value;
  }
  if (!is_study || kind != "safety") return {};
  std::vector<safety::Condition> conds;
  try {
    conds = safety::conditions(mode, ablation);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(study.string(), "experiment.mode", mode, e.what());
  }
  std::vector<fs::path> cells;
  for (const auto& e : fs::directory_iterator(dir / "safety", ec))
    if (e.path().extension() == ".txt") cells.push_back(e.path());
  std::sort(cells.begin(), cells.end());
  std::vector<safety::RunResult> results;
  for (const auto& c : cells) {
    std::ifstream in(c);
    std::string hash, line;
    std::getline(in, hash);
    std::getline(in, line);
    try {
      results.push_back(safety::parseResultLine(line));
    } catch (const std::exception& e) {
      throw ConfigError(c.string(), "line 2", line.substr(0, 60), e.what());
    }
    if (results.back().condition >= conds.size())
      throw ConfigError(c.string(), "condition", std::to_string(results.back().condition),
                        "is not a condition of mode " + mode);
  }
  if (results.empty()) return {};
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
    return std::tie(a.index, a.condition) < std::tie(b.index, b.condition);
  });
  const auto stats = safety::summarise(results, conds);
  std::uint64_t n = 0, sd = 0;
  try {
    n = std::stoull(count), sd = std::stoull(seed);
  } catch (const std::exception&) {
    throw ConfigError(study.string(), "experiment.count, seed", count + ", " + seed, "must be whole numbers");
  }
  return recordings::flattenJson(safety::jsonText(stats, results, conds, static_cast<std::size_t>(n), sd),
                                 study.string());
}

}  // namespace

std::string folderReportHtml(const std::string& dir, const std::string& skip, const ReportOptions&) {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::path skip_path = skip.empty() ? fs::path() : fs::weakly_canonical(skip, ec);
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    // A link loop (a.json -> b.json -> a.json) or a dangling link is neither: skipped, never an error.
    std::error_code entry;
    if (it->is_directory(entry) && !skip_path.empty() &&
        fs::weakly_canonical(it->path(), entry) == skip_path) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(entry)) files.push_back(it->path());
  }
  if (ec) throw ConfigError(dir, "", "", "cannot be listed: " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<FolderSession> sessions;
  std::vector<std::pair<fs::path, std::vector<recordings::FlatLeaf>>> safety;
  std::vector<std::string> ignored;
  // A results folder's cells from its index where it holds them whole (study::analyzedFromIndex): the
  // frames of a 30 MB session are parsed only when the index cannot stand for them.
  std::map<std::string, study::CellRow> index_rows;
  std::map<std::int64_t, std::map<std::string, std::optional<double>>> index_columns;
  if (const fs::path db = fs::path(dir) / "study.sqlite";
      recordings::isStudyFolder(dir) && fs::is_regular_file(db, ec)) {
    try {
      for (auto& r : study::StudyIndex::readCells(db.string())) index_rows[r.session] = r;
      index_columns = study::StudyIndex::readMetrics(db.string());
    } catch (const std::exception&) {
      index_rows.clear();  // unreadable: every session from its frames (the status section says why)
    }
  }
  std::size_t from_index = 0;
  for (const auto& p : files) {
    const std::string rel = fs::relative(p, dir, ec).string();
    if (p.extension() != ".json") {
      ignored.push_back(rel);
      continue;
    }
    const std::string head = peek(p);
    if (head.find("\"pavtrainer-session\"") != std::string::npos) {
      std::optional<study::AnalyzedFile> indexed;
      if (const auto row = index_rows.find(rel); row != index_rows.end())
        if (const auto c = index_columns.find(row->second.cell); c != index_columns.end())
          indexed = study::analyzedFromIndex(p.string(), row->second, c->second);
      from_index += indexed ? 1 : 0;
      auto r = indexed ? std::move(*indexed) : study::analyzeSessionFile(p.string());
      FolderSession fsn;
      fsn.summary = std::move(r.summary);
      fsn.a = std::move(r.a);
      fsn.a.path = rel;
      fsn.scenario = r.header.scenario.name;
      fsn.outcome = fsn.summary.outcome;
      fsn.lesson = std::move(r.lesson);
      sessions.push_back(std::move(fsn));
    } else if (head.find("\"pavtrainer-safety\"") != std::string::npos) {
      safety.emplace_back(p, recordings::flattenJsonFile(p.string()));
    } else {
      ignored.push_back(rel);
    }
  }
  if (auto leaves = studySafety(dir); !leaves.empty())
    safety.emplace_back(fs::path(dir) / "safety", std::move(leaves));
  if (sessions.empty() && safety.empty()) {
    throw ConfigError(
        dir, "", "(" + std::to_string(files.size()) + " files)",
        "holds no session (\"pavtrainer-session\") and no safety suite output (\"pavtrainer-safety\")");
  }
  std::string html = pageHead("PAV Trainer: " + dir);
  html += "<h1>" + esc(dir) + "</h1>\n<p class=\"note\">" + std::to_string(sessions.size()) + " sessions (" +
          std::to_string(from_index) + " of them from the study index, the rest from their frames), " +
          std::to_string(safety.size()) + " safety suite outputs, " + std::to_string(ignored.size()) +
          " other files.</p>\n";
  html += studyStatusSection(dir);
  if (!sessions.empty()) {
    std::vector<recordings::AnalyzedSession> analyzed;
    for (const auto& s : sessions) analyzed.push_back(s.a);
    // The experiment's order of its conditions (a results folder's study.json), not the alphabet's.
    std::vector<std::string> order;
    if (recordings::isStudyFolder(dir)) {
      try {
        order = recordings::readStudyFolder(dir).conditions;
      } catch (const ConfigError&) {
      }  // the study status section says what is wrong with it
    }
    html += pairedSection(analyzed, order);
    const auto stats = recordings::byCondition(analyzed, order);
    std::vector<std::string> conditions;
    for (const auto& st : stats) conditions.push_back(st.condition);
    html += "<h2 id=\"conditions\">Per condition: mean and 95 % confidence interval</h2>\n";
    html +=
        "<p class=\"note\">Each point: the mean over the condition's sessions where the metric is defined "
        "(n); the bar: mean &plusmn; t<sub>0.975, n&minus;1</sub> sd / &radic;n (none for n &lt; 2), except "
        "for counts (unit <code>count</code>), whose bar is the exact Poisson (Garwood) interval of the mean "
        "count, never below zero. Pooled over participants: the paired comparison above is the test of the "
        "conditions. The columns of docs/metrics.md (metrics, airspace, haptic cues), recomputed from each "
        "session's frames as analyze does.</p>\n<div class=\"grid\">";
    const std::size_t K = recordings::analysisColumnCount();
    const auto interval = [&](const recordings::ConditionStats& st, std::size_t m) {
      auto p = meanPoint(st.condition, st.mean[m], st.sd[m], st.n_defined[m]);
      if (std::string_view(recordings::analysisColumnUnit(m)) == "count" && st.mean[m] &&
          st.n_defined[m] > 0) {
        const auto [lo, hi] = recordings::poissonMeanCi95(
            std::round(*st.mean[m] * static_cast<double>(st.n_defined[m])), st.n_defined[m]);
        p.lo = lo, p.hi = hi;
      }
      return p;
    };
    for (std::size_t m = 0; m < K; ++m) {
      const std::string name = recordings::analysisColumnName(m), unit = recordings::analysisColumnUnit(m);
      ErrorBarChart c;
      c.id = "metric-" + name;
      c.title = name;
      c.x_label = "condition";
      c.y_label = name + " [" + unit + "]";
      c.categories = conditions;
      ErrorSeries ser{
          unit == "count" ? "mean, 95 % Poisson interval" : "mean \u00b1 95 % CI", paletteColour(0), {}};
      for (const auto& st : stats) {
        if (!st.mean[m]) continue;
        ser.points.push_back(interval(st, m));
      }
      if (ser.points.empty()) continue;  // defined for no session (no airways, never stopped)
      c.series.push_back(std::move(ser));
      html += errorBarChartSvg(c, 492, 270);
    }
    html += "</div>\n";
    Table ct{{"metric", "unit"}, {}, ""};
    for (const auto& st : stats)
      ct.head.push_back((st.condition.empty() ? std::string("(none)") : st.condition) + " (" +
                        std::to_string(st.n_sessions) + ")");
    for (std::size_t m = 0; m < K; ++m) {
      if (std::none_of(stats.begin(), stats.end(), [&](const auto& st) { return st.mean[m].has_value(); }))
        continue;
      std::vector<std::string> row = {esc(recordings::analysisColumnName(m)),
                                      esc(recordings::analysisColumnUnit(m))};
      for (const auto& st : stats) {
        const auto p = interval(st, m);
        row.push_back(!st.mean[m]
                          ? "n/a"
                          : num(p.value) + (p.hi > p.lo ? " [" + num(p.lo) + ", " + num(p.hi) + "]" : "") +
                                " (n " + std::to_string(st.n_defined[m]) + ")");
      }
      ct.rows.push_back(row);
    }
    html += tableHtml(ct);
    html += lessonSection(sessions);
    html += "<h2 id=\"sessions\">Sessions</h2>\n";
    Table st{{"file", "scenario", "participant", "condition", "assist", "status", "outcome", "collisions",
              "min separation [m]", "completion time [s]"},
             {},
             ""};
    for (const auto& s : sessions) {
      st.rows.push_back({esc(s.a.path), esc(s.scenario), esc(s.a.participant), esc(s.a.condition),
                         s.a.assist ? "on" : "off", esc(s.a.status),
                         "<span class=\"" + esc(s.outcome) + "\">" + esc(s.outcome) + "</span>",
                         opt(column(s.a, "collisions")), opt(column(s.a, "min_separation")),
                         opt(column(s.a, "completion_time"))});
    }
    html += tableHtml(st);
  }
  if (!safety.empty()) {
    html += "<h2 id=\"safety\">Safety suite</h2>\n";
    for (std::size_t i = 0; i < safety.size(); ++i)
      html += safetySection(safety[i].first, fs::relative(safety[i].first, dir, ec).string(),
                            safety[i].second, i);
  }
  if (!ignored.empty()) {
    std::string list;
    for (std::size_t i = 0; i < ignored.size() && i < 50; ++i) list += (i ? ", " : "") + ignored[i];
    html += "<p class=\"note\">Not read (neither a session nor a safety output): " + esc(list) +
            (ignored.size() > 50 ? ", ..." : "") + "</p>\n";
  }
  html += pageFoot("");
  return html;
}

std::string writeReport(const std::string& input, const std::string& out_dir, const ReportOptions& options) {
  std::error_code ec;
  const auto in_status = fs::status(input, ec);
  if (!fs::exists(in_status)) throw ConfigError(input, "", "", "does not exist");
  const bool folder = fs::is_directory(in_status);
  if (!folder && !fs::is_regular_file(in_status)) {
    throw ConfigError(input, "", "", "is neither a session file nor a folder (a device, fifo or socket)");
  }
  if (out_dir.empty()) throw ConfigError("(command line)", "--out", "\"\"", "must name a folder");
  const auto out_status = fs::status(out_dir, ec);
  const bool existed = fs::exists(out_status);
  if (existed && !fs::is_directory(out_status)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "is a file, not a folder (the report is OUT/index.html)");
  }
  if (existed && fs::equivalent(out_dir, input, ec)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "is the input folder: name another folder for the report");
  }
  const fs::path parent = fs::absolute(out_dir, ec).parent_path();
  if (!existed && !fs::is_directory(parent, ec)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "cannot be created: " + parent.string() + " is not a folder");
  }
  const std::string index = (fs::path(out_dir) / "index.html").string();
  std::vector<std::string> inputs;
  if (!folder) inputs.push_back(input);
  // An existing OUT/index.html is replaced (a derived output) unless it is not a regular file or is the
  // input.
  if (existed) recordings::checkOutputs(inputs, {{"--out", index, recordings::OutputKind::kDerived}}, false);
  // Built whole before anything is written: a bad session leaves no folder and no page.
  const std::string html =
      folder ? folderReportHtml(input, out_dir, options) : sessionReportHtml(input, options);
  if (!existed && !fs::create_directory(out_dir, ec) && ec) {
    throw ConfigError("(command line)", "--out", out_dir, "cannot be created: " + ec.message());
  }
  try {
    recordings::writeFileAtomically(index, html);
  } catch (...) {
    if (!existed) fs::remove(out_dir, ec);
    throw;
  }
  return index;
}

}  // namespace pav::report

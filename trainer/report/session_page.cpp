#include "trainer/report/session_page.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_analysis.hpp"
#include "recordings/json/json_flat.hpp"
#include "recordings/session/extra_fields.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/render/charts/flight_plot.hpp"
#include "trainer/report/html.hpp"
#include "trainer/report/map_svg.hpp"
#include "trainer/report/svg.hpp"

namespace pav::report {
namespace {

struct DecimatedPanel {
  trainer::PlotPanel panel;  // labels, colours, guides and ranges; y values: the decimated ones (for fit)
  std::vector<MinMaxDecimator> series;
};

// The one read of the session: the analysis every reader shares (recordings::SessionAnalysis: summary,
// metrics, airspace metrics, cue statistics), and beside it what the page draws: the decimated series, the
// trajectory's samples, the events.
class SessionPass final : public recordings::SessionVisitor {
 public:
  explicit SessionPass(const ReportOptions& o) : o_(o), analysis_(analysisOptions()) {}

  void header(const recordings::Session& h) override {
    analysis_.header(h);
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
  }

  void frame(const recordings::Frame& f) override {
    analysis_.frame(f);
    feed(scratch_flight_, flight_, f, &trainer::appendFlightFrame);
    feed(scratch_cmd_, cmd_, f, &trainer::appendCommandFrame);
    hapticFields(f);
    if (n_ % stride_ == 0) path_.push_back({f.t_s, f.p_WB});
    last_ = PathSample{f.t_s, f.p_WB};
    if (n_ == 0) t_first_ = f.t_s;
    t_last_ = f.t_s;
    ++n_;
  }
  void event(const recordings::Event& e) override {
    analysis_.event(e);
    events_.push_back(e);
  }
  void status(const std::string& s) override {
    analysis_.status(s);
    status_ = s;
  }
  void summaryLeaves(const std::vector<recordings::FlatLeaf>& leaves) override { summary_leaves_ = leaves; }
  void tlx(const recordings::Tlx& t) override { analysis_.tlx(t); }
  void sagat(const recordings::Sagat& g) override { analysis_.sagat(g); }

  // After the read: the series' last buckets and their ranges, the analysis' results.
  void finish(const std::string& path) {
    if (last_ && (path_.empty() || path_.back().t_s != last_->t_s)) path_.push_back(*last_);
    for (auto* set : {&flight_, &cmd_}) {
      for (auto& d : *set) {
        for (std::size_t k = 0; k < d.series.size(); ++k) {
          d.series[k].finish();
          d.panel.series[k].y = d.series[k].y();
        }
      }
    }
    fit(flight_, &trainer::fitFlightPanels);
    fit(cmd_, &trainer::fitCommandPanels);
    for (auto& h : haptic_) h.finish();
    analyzed_ = analysis_.result(path);
  }

  const ReportOptions& o_;
  recordings::Session h_;
  std::size_t expected_ = 0, per_bucket_ = 1, stride_ = 1, n_ = 0;
  std::vector<trainer::PlotPanel> scratch_flight_, scratch_cmd_;
  std::vector<DecimatedPanel> flight_, cmd_;
  std::vector<std::string> haptic_names_;
  std::vector<MinMaxDecimator> haptic_;
  std::vector<PathSample> path_;
  std::optional<PathSample> last_;
  double t_first_ = 0.0, t_last_ = 0.0;
  std::vector<recordings::Event> events_;
  std::string status_ = "completed";
  std::vector<recordings::FlatLeaf> summary_leaves_;
  recordings::AnalyzedFile analyzed_;  // summary, a.airspace, a.cues

 private:
  // The page shows a lesson's result as recorded (summary_leaves_), not recomputed.
  static recordings::SessionAnalysisOptions analysisOptions() {
    recordings::SessionAnalysisOptions o;
    o.lesson = false;
    return o;
  }
  // Every haptics.* field but the law, each a series in the order first seen.
  void hapticFields(const recordings::Frame& f) {
    namespace hf = recordings::haptic_fields;
    for (const auto& e : f.extra) {
      if (e.name.rfind(hf::kPrefix, 0) != 0 || e.name == hf::kLaw) continue;
      auto it = std::find(haptic_names_.begin(), haptic_names_.end(), e.name);
      if (it == haptic_names_.end()) {
        haptic_names_.push_back(e.name);
        haptic_.emplace_back(per_bucket_);
        it = haptic_names_.end() - 1;
      }
      haptic_[static_cast<std::size_t>(it - haptic_names_.begin())].add(f.t_s,
                                                                        e.value.value_or(std::nan("")));
    }
  }
  using Append = void (*)(std::vector<trainer::PlotPanel>&, const recordings::Frame&);
  // The frame through flight_plot's own series selection, one value per series, then into the decimators.
  static void feed(std::vector<trainer::PlotPanel>& scratch, std::vector<DecimatedPanel>& out,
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
  using Fit = void (*)(std::vector<trainer::PlotPanel>&, const recordings::Scenario&);
  void fit(std::vector<DecimatedPanel>& set, Fit fit_panels) const {
    std::vector<trainer::PlotPanel> panels;
    for (auto& d : set) panels.push_back(d.panel);
    fit_panels(panels, h_.scenario);
    for (std::size_t i = 0; i < panels.size(); ++i) set[i].panel = panels[i];
  }

  recordings::SessionAnalysis analysis_;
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

// The time axis of the charts, and the events drawn on it: dotted lines, all of them when few, else the key
// types (the timeline below shows every one).
struct TimeAxis {
  double t0, t1;
  std::vector<VMarker> markers;
  std::string marker_legend;
  void mark(LineChart& c) const {
    c.markers = markers;
    c.marker_legend = markers.empty() ? "" : marker_legend;
  }
};

TimeAxis timeAxis(const SessionPass& s) {
  TimeAxis a;
  a.t0 = s.n_ ? s.t_first_ : 0.0;
  a.t1 = s.n_ && s.t_last_ > a.t0 ? s.t_last_ : a.t0 + 1.0;
  const bool all = s.events_.size() <= 40;
  for (const auto& e : s.events_) {
    if (all || keyEventTypes().count(e.type))
      a.markers.push_back({e.t_s, e.type + " at t = " + num(e.t_s) + " s"});
  }
  a.marker_legend =
      a.markers.size() == s.events_.size() ? "event (timeline below)" : "key event (all: timeline below)";
  return a;
}

std::string panelChart(const std::string& id, const DecimatedPanel& d, const TimeAxis& axis) {
  LineChart c;
  c.id = id;
  c.title = d.panel.title;
  c.x_label = "t [s]";
  c.y_label = d.panel.y_label;
  c.x_min = axis.t0, c.x_max = axis.t1;
  c.y_min = d.panel.y_min, c.y_max = d.panel.y_max;
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    const auto& ps = d.panel.series[k];
    c.series.push_back({ps.label, d.series[k].t(), d.series[k].y(), rgbOf(ps.rgb), ps.dashed});
  }
  for (const auto& g : d.panel.guides) c.guides.push_back({g.y, g.label});
  axis.mark(c);
  return lineChartSvg(c, kWidth, 250);
}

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

std::string forcesSection(const SessionPass& s, const TimeAxis& axis) {
  std::string html = "<h2 id=\"forces\">Forces and control inputs (as the paper's Figures 7&ndash;9)</h2>\n";
  html += "<p class=\"note\">" + esc(trainer::flightTitle(s.h_)) +
          ". Solid: the assist's correction; dashed: the pilot's command.</p>\n";
  static const char* kFlightIds[] = {"force", "attitude", "thrust", "distance", "lateral", "forward"};
  for (std::size_t i = 0; i < s.flight_.size(); ++i)
    html += panelChart(std::string("flight-") + kFlightIds[i % 6], s.flight_[i], axis) + "\n";
  html += "<h2 id=\"commands\">Commands: pilot, assist and total</h2>\n";
  static const char* kCmdIds[] = {"roll", "pitch", "thrust"};
  for (std::size_t i = 0; i < s.cmd_.size(); ++i)
    html += panelChart(std::string("commands-") + kCmdIds[i % 3], s.cmd_[i], axis) + "\n";
  return html;
}

// The haptic fields by what they measure (one chart each, so every axis has one unit).
struct HapticGroup {
  const char* id;
  const char* prefix;  // of the name after "haptics."; "" for anything the others do not take
  const char* title;
  const char* y_label;
};
constexpr HapticGroup kHapticGroups[] = {
    {"haptics-cue", "cue_", "the cue on the stick per axis (haptics.cue_*)", "cue [full scale]"},
    {"haptics-stiffness", "stiffness_", "the extra spring stiffness per axis (haptics.stiffness_*)",
     "stiffness [full scale]"},
    {"haptics-intensity", "", "intensity, vibration, saturation (haptics.*)", "[0, 1]"},
    {"haptics-ttc", "ttc", "time to collision the cue saw (haptics.ttc)", "ttc [s]"},
    {"haptics-potential", "potential", "the field's potential the cue saw (haptics.potential)",
     "potential [field units]"}};

std::size_t hapticGroupOf(const std::string& field) {
  for (std::size_t g = 0; g < std::size(kHapticGroups); ++g)
    if (*kHapticGroups[g].prefix && field.rfind(kHapticGroups[g].prefix, 0) == 0) return g;
  return std::size_t{2};
}

// A group's chart; "" when it has no field, or when its values are all zero (a law's unused outputs:
// stiffness under the force law): those are named in all_zero, not drawn.
std::string hapticChart(const SessionPass& s, std::size_t g, const TimeAxis& axis,
                        std::vector<std::string>& all_zero) {
  LineChart c;
  c.id = kHapticGroups[g].id;
  c.title = kHapticGroups[g].title;
  c.x_label = "t [s]";
  c.y_label = kHapticGroups[g].y_label;
  c.x_min = axis.t0, c.x_max = axis.t1;
  bool nonzero = false;
  const std::size_t prefix = std::string(recordings::haptic_fields::kPrefix).size();
  for (std::size_t k = 0; k < s.haptic_names_.size(); ++k) {
    const std::string field = s.haptic_names_[k].substr(prefix);
    if (hapticGroupOf(field) != g) continue;
    const auto& y = s.haptic_[k].y();
    nonzero = nonzero || std::any_of(y.begin(), y.end(), [](double v) { return std::isfinite(v) && v != 0; });
    c.series.push_back({field, s.haptic_[k].t(), y, paletteColour(c.series.size()), false});
  }
  if (c.series.empty()) return "";
  if (!nonzero) {
    for (const auto& ser : c.series) all_zero.push_back(ser.label);
    return "";
  }
  axis.mark(c);
  return lineChartSvg(c, kWidth, 240) + "\n";
}

std::string cueStatsHtml(const haptics::CueStats& st) {
  Table t{{"cue statistic", "roll", "pitch", "throttle"}, {}, ""};
  t.rows.push_back(
      {"mean |cue| [full scale]", num(st.mean_abs[0]), num(st.mean_abs[1]), num(st.mean_abs[2])});
  t.rows.push_back({"max |cue| [full scale]", num(st.max_abs[0]), num(st.max_abs[1]), num(st.max_abs[2])});
  t.rows.push_back({"sign reversals", std::to_string(st.sign_reversals[0]),
                    std::to_string(st.sign_reversals[1]), std::to_string(st.sign_reversals[2])});
  return tableHtml(t) + "<p class=\"note\">intensity: mean " + num(st.mean_intensity) + ", max " +
         num(st.max_intensity) + "; active " + num(st.time_active_s) + " s, saturated " +
         num(st.time_saturated_s) + " s.</p>\n";
}

std::string hapticSection(const SessionPass& s, const TimeAxis& axis) {
  if (s.haptic_names_.empty()) return "";
  std::string html = "<h2 id=\"haptics\">Haptic cue (" + esc(s.h_.haptics) + " law)</h2>\n";
  std::vector<std::string> all_zero;
  for (std::size_t g = 0; g < std::size(kHapticGroups); ++g) html += hapticChart(s, g, axis, all_zero);
  if (!all_zero.empty()) {
    std::string names;
    for (const auto& n : all_zero) names += (names.empty() ? "" : ", ") + n;
    html += "<p class=\"note\">Zero (or null) throughout, not drawn: " + esc(names) + ".</p>\n";
  }
  if (s.analyzed_.a.cues) html += cueStatsHtml(*s.analyzed_.a.cues);
  return html;
}

std::string eventsSection(const SessionPass& s, const TimeAxis& axis, std::size_t listed) {
  std::string html = "<h2 id=\"events\">Events</h2>\n";
  std::vector<TimelineRow> rows;
  for (const auto& e : s.events_) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const TimelineRow& r) { return r.type == e.type; });
    if (it == rows.end()) {
      rows.push_back({e.type, paletteColour(rows.size()), {}});
      it = rows.end() - 1;
    }
    it->events.push_back({e.t_s, e.detail});
  }
  if (rows.empty()) return html + "<p class=\"note\">No events.</p>\n";
  html += timelineSvg("events", "events over time (" + std::to_string(s.events_.size()) + ")", rows, axis.t0,
                      axis.t1, kWidth) +
          "\n";
  Table t{{"t [s]", "type", "detail"}, {}, ""};
  for (std::size_t i = 0; i < s.events_.size() && i < listed; ++i) {
    const auto& e = s.events_[i];
    t.rows.push_back({num(e.t_s), esc(e.type), esc(e.detail)});
  }
  html += tableHtml(t);
  if (s.events_.size() > listed)
    html += "<p class=\"note\">" + std::to_string(s.events_.size() - listed) +
            " more events are drawn on the timeline, not listed.</p>\n";
  return html;
}

std::string outcomeSection(const SessionPass& s) {
  const auto& su = s.analyzed_.summary;
  std::string html = "<h2 id=\"metrics\">Outcome and metrics</h2>\n<div class=\"grid\"><div>" +
                     summaryTable(su) + "</div><div>" + metricsTable(su.metrics) + "</div>";
  if (s.analyzed_.a.airspace) html += "<div>" + airspaceTable(*s.analyzed_.a.airspace) + "</div>";
  html +=
      "</div>\n<p class=\"note\">Recomputed from the frames and events as analyze does "
      "(docs/metrics.md).</p>\n";
  const auto& leaves = s.summary_leaves_;
  const bool lesson = std::any_of(leaves.begin(), leaves.end(), [](const auto& l) {
    return l.path == "lesson" || l.path.rfind("lesson.", 0) == 0 || l.path.rfind("lesson[", 0) == 0;
  });
  if (lesson) html += "<h2 id=\"lesson\">Lesson result</h2>\n" + leavesTable(leaves, "lesson");
  return html;
}

// A clock bearing as the window offers it: "2 o'clock (61.3 deg)".
std::string clock(double b) {
  const int hour = static_cast<int>(std::lround(b / recordings::kSagatClockStep_deg)) % 12;
  return std::to_string(hour == 0 ? 12 : hour) + " o'clock (" + num(b) + "&deg;)";
}

std::string sagatTruthText(const recordings::SagatItem& it) {
  if (!it.truth.distance_m)
    return it.query == recordings::SagatQuery::kGate ? "no gate" : "none within 1000 m";
  std::string t = num(*it.truth.distance_m) + " m";
  if (recordings::sagatHasBearing(it.query))
    t += it.truth.bearing_deg ? ", " + clock(*it.truth.bearing_deg) : ", steeply above or below (not scored)";
  return t;
}

std::string sagatAnswerText(const recordings::SagatItem& it) {
  using K = recordings::SagatAnswer::Kind;
  if (it.answer.kind == K::kUnknown) return "don't know";
  if (it.answer.kind == K::kNone) return "none within 1000 m";
  std::string t = num(it.answer.distance_m) + " m";
  if (recordings::sagatHasBearing(it.query)) t += ", " + clock(it.answer.bearing_deg);
  return t;
}

// The workload and awareness the pilot reported: the NASA-TLX and the SAGAT probes, item by item against the
// truth at the frozen tick (docs/studies.md).
std::string probesSection(const SessionPass& s) {
  const auto& a = s.analyzed_.a;
  if (!a.tlx && !a.sagat) return {};
  std::string html = "<h2 id=\"probes\">Workload and awareness</h2>\n";
  if (a.tlx) {
    Table t{{"NASA-TLX subscale", "rating (0-100)"}, {}, ""};
    for (std::size_t i = 0; i < recordings::kTlxScales; ++i)
      t.rows.push_back({esc(recordings::kTlxScaleNames[i]), std::to_string(a.tlx->ratings[i])});
    t.rows.push_back({"raw TLX (mean)", num(recordings::tlxRaw(a.tlx->ratings))});
    if (a.tlx->weights)
      t.rows.push_back({"weighted TLX", num(recordings::tlxWeighted(a.tlx->ratings, *a.tlx->weights))});
    html += tableHtml(t) + "<p class=\"note\">Answered by " +
            (a.tlx->source == "model" ? std::string("the simulated participant's model") : "the pilot") +
            " after the flight.</p>\n";
  }
  if (a.sagat) {
    Table t{{"probe", "t [s]", "query", "truth", "answer", "scored"}, {}, ""};
    for (std::size_t k = 0; k < a.sagat->probes.size(); ++k) {
      const auto& p = a.sagat->probes[k];
      for (const auto& it : p.items) {
        const bool right = recordings::sagatCorrect(it);
        t.rows.push_back(
            {std::to_string(k + 1), num(p.t_s), esc(recordings::sagatQueryKey(it.query)), sagatTruthText(it),
             sagatAnswerText(it),
             std::string("<span class=\"") + (right ? "SAFE\">right" : "CRASH\">wrong") + "</span>"});
      }
    }
    const auto score = recordings::sagatScore(*a.sagat);
    html += tableHtml(t) + "<p class=\"note\">SAGAT: " + std::to_string(a.sagat->probes.size()) +
            " freeze probes answered by " +
            (a.sagat->source == "model" ? std::string("the simulated participant's model") : "the pilot") +
            ", score " + (score ? num(*score) : std::string("n/a")) +
            " (the share right: distance within 25 % or 2 m, bearing within 30&deg;).</p>\n";
  }
  return html;
}

}  // namespace

std::string sessionReportHtml(const std::string& path, const ReportOptions& options) {
  SessionPass s(options);
  recordings::readSession(path, s);
  s.finish(path);
  const auto& sc = s.h_.scenario;
  const std::string& outcome = s.analyzed_.summary.outcome;
  std::string html = pageHead("PAV Trainer: " + sc.name);
  html += "<h1>" + esc(sc.name) + ": <span class=\"" + esc(outcome) + "\">" + esc(outcome) + "</span></h1>\n";
  html += factsTable(s, path);
  const MapInput map{sc, s.path_, s.events_, outcome};
  html += "<h2 id=\"trajectory\">Trajectory</h2>\n" + mapSvg(map, false) + "\n" + mapSvg(map, true) + "\n";
  const TimeAxis axis = timeAxis(s);
  html += forcesSection(s, axis);
  html += hapticSection(s, axis);
  html += eventsSection(s, axis, options.listed_events);
  html += outcomeSection(s);
  html += probesSection(s);
  html += pageFoot("Time series: " + std::to_string(s.n_) +
                   " frames drawn as the minimum and maximum of each bucket of " +
                   std::to_string(s.per_bucket_) + " frames; trajectory: every " + std::to_string(s.stride_) +
                   " frame(s) and the last (" + std::to_string(s.path_.size()) + " points).");
  return html;
}

}  // namespace pav::report

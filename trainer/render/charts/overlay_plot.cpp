#include "trainer/render/charts/overlay_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "recordings/json/json_flat.hpp"
#include "recordings/json/scenario_file.hpp"
#include "trainer/render/charts/flight_plot.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"
#include "trainer/render/charts/trajectory_canvas.hpp"
#include "trainer/world/city.hpp"

namespace pav::trainer {
namespace {

using Rgb = std::array<std::uint8_t, 3>;
// Tableau's ten, distinct for up to ten sessions (then they repeat).
constexpr Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40},   {44, 160, 44},   {255, 127, 14}, {148, 103, 189},
                            {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Rgb colourOf(std::size_t k) {
  return kPalette[k % 10];
}

// The attributes a session's label may name, key -> value.
std::map<std::string, std::string> attributes(const recordings::Session& s) {
  std::map<std::string, std::string> a;
  for (const auto& leaf : recordings::flattenJson(recordings::scenarioJson(s.scenario), "scenario")) {
    if (leaf.path == "description" || leaf.path == "trains") continue;
    a[leaf.path] = leaf.value;
  }
  // "assist": true, or {"on": true, "mode": "improved", ...}: one key for the mode either way.
  a["assist.mode"] = s.scenario.assist_mode == avoidance::AssistMode::kImproved ? "improved" : "paper";
  a["assist"] = s.scenario.assist ? "on" : "off";
  a.erase("assist.on");
  a["pilot"] = s.pilot;
  a["haptics"] = s.haptics;
  a["participant"] = s.participant;
  return a;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k) out += (k ? sep : "") + parts[k];
  return out;
}

// The keys whose values differ between the sessions (a key missing from one counts as different).
std::vector<std::string> differingKeys(const std::vector<std::map<std::string, std::string>>& attrs) {
  std::set<std::string> keys;
  for (const auto& a : attrs)
    for (const auto& [k, v] : a) keys.insert(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    std::set<std::string> values;
    for (const auto& a : attrs) values.insert(a.count(k) ? a.at(k) : "(none)");
    if (values.size() > 1) out.push_back(k);
  }
  // The scenario's name and seed first, then the rest in key order.
  for (const char* first : {"seed", "name"}) {
    const auto it = std::find(out.begin(), out.end(), first);
    if (it != out.end()) std::rotate(out.begin(), it, it + 1);
  }
  return out;
}

// The keys the sessions' --set overrides name first (in the order the headers give them): what the engineer
// changed leads the labels and the title, ahead of what a change implies (assist.mode=improved resolves a
// dozen assist keys).
std::vector<std::string> overridesFirst(std::vector<std::string> keys,
                                        const std::vector<recordings::Session>& sessions) {
  std::vector<std::string> named;
  for (const auto& s : sessions)
    for (const auto& o : s.overrides) {
      const std::string key = o.substr(0, o.find('='));
      if (std::find(named.begin(), named.end(), key) == named.end()) named.push_back(key);
    }
  auto front = keys.begin();
  for (const auto& key : named) {
    const auto it = std::find(front, keys.end(), key);
    if (it != keys.end()) std::rotate(front, it, it + 1), ++front;
  }
  return keys;
}

// Values of a session's frames at the master time axis: the frame at or before each t, none past its end.
std::vector<std::size_t> sampleIndex(const recordings::Session& s, const std::vector<double>& t) {
  std::vector<std::size_t> idx(t.size(), std::numeric_limits<std::size_t>::max());
  if (s.frames.size() < 2) return idx;
  const double dt = s.frames[1].t_s - s.frames[0].t_s;
  std::size_t j = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (j + 1 < s.frames.size() && s.frames[j + 1].t_s <= t[i] + 1e-12) ++j;
    if (t[i] + 1e-12 >= s.frames[j].t_s && t[i] <= s.frames.back().t_s + 0.5 * dt) idx[i] = j;
  }
  return idx;
}

std::string overlayTitle(const std::vector<recordings::Session>& sessions,
                         const std::vector<std::string>& keys, const std::string& what) {
  std::set<std::string> names, assists;
  for (const auto& s : sessions) {
    names.insert(s.scenario.name);
    assists.insert(assistText(s.scenario));
  }
  std::vector<std::string> differ = keys;
  if (differ.size() > 4) differ.resize(4), differ.push_back("...");
  return join({names.begin(), names.end()}, ", ") + ": " + what + ", " + std::to_string(sessions.size()) +
         " sessions" + (assists.size() == 1 ? ", " + *assists.begin() : "") +
         (differ.empty() ? "" : "; what-if " + join(differ, ", "));
}

// Every session's path in its colour, an impact as its colour's cross, over the first session's city, static
// obstacles and the ground (from the side); the first session's start as a black square.
bool drawOverlayTrajectories(TrajectoryCanvas& canvas, const std::vector<recordings::Session>& sessions,
                             int axis, bool side, const Rgb& obstacle, const Rgb& ground) {
  std::vector<Eigen::Vector3d> path;
  for (const auto& s : sessions)
    for (const auto& f : s.frames) path.push_back(f.p_WB);
  const bool buildings = canvas.fillBuildings(sessions.front().scenario, side, path) > 0;
  for (const auto& b : sessions.front().scenario.obstacles) {
    if (!b.moving()) canvas.fillObstacle(b, axis, obstacle);
  }
  if (side) canvas.fillGround(ground);
  for (std::size_t k = 0; k < sessions.size(); ++k) {
    const auto& fr = sessions[k].frames;
    const Rgb c = colourOf(k);
    for (std::size_t i = 1; i < fr.size(); ++i) canvas.segment(fr[i - 1].p_WB, fr[i].p_WB, axis, c);
    for (const auto& e : sessions[k].events) {
      if (!e.impact) continue;
      const int x0 = canvas.px(e.impact->p_W.x()), y0 = canvas.py(e.impact->p_W[axis]);
      for (int d = -6; d <= 6; ++d)
        canvas.put(x0 + d, y0 + d, c), canvas.put(x0 + d, y0 - d, c), canvas.put(x0 + d + 1, y0 + d, c);
    }
  }
  if (!sessions.front().frames.empty()) {
    const auto& p = sessions.front().frames.front().p_WB;
    for (int d = -4; d <= 4; ++d)
      for (int e = -4; e <= 4; ++e) canvas.put(canvas.px(p.x()) + d, canvas.py(p[axis]) + e, {0, 0, 0});
  }
  return buildings;
}

// The legend: a band of each session's colour with its label, as a discrete colour bar (the ramp runs bottom
// to top: the last session first, so the first is at the top beside its label), then the swatches. Where
// the bands would be thinner than a line of text (many sessions on a flat image), the sessions are swatches
// too, a line each under the image, so no two labels overlap.
ColourBar overlayBar(const std::vector<std::string>& labels, int bar_px, bool side, bool buildings,
                     bool obstacles, const Rgb& obstacle, const Rgb& ground) {
  ColourBar bar;
  bar.label = "";
  const std::size_t n = labels.size();
  if (static_cast<double>(bar_px) / static_cast<double>(n) >= 14.0) {
    for (std::size_t k = n; k-- > 0;)
      for (int r = 0; r < 16; ++r) bar.ramp.push_back(colourOf(k));
    for (std::size_t k = 0; k < n; ++k)
      bar.ticks.emplace_back(1.0 - (static_cast<double>(k) + 0.5) / static_cast<double>(n), labels[k]);
  } else {
    for (std::size_t k = 0; k < n; ++k) bar.swatches.emplace_back(colourOf(k), labels[k]);
  }
  if (obstacles) bar.swatches.emplace_back(obstacle, "static obstacle");
  bar.swatches.emplace_back(Rgb{0, 0, 0}, "start");
  bar.swatches.emplace_back(Rgb{120, 120, 120}, "x: impact");
  if (buildings) bar.swatches.emplace_back(Rgb{150, 150, 150}, buildingLegend(side));
  if (side) bar.swatches.emplace_back(ground, "ground z = 0");
  return bar;
}

void writeOverlayTrajectory(const std::vector<recordings::Session>& sessions,
                            const std::vector<std::string>& labels, const std::vector<std::string>& keys,
                            const std::string& path, bool side) {
  const int axis = side ? 2 : 1;
  ValueRange rx, ry;
  for (const auto& s : sessions)
    for (const auto& f : s.frames) rx.add(f.p_WB.x()), ry.add(f.p_WB[axis]);
  for (const auto& b : sessions.front().scenario.obstacles) {
    if (!b.moving()) addExtent(b, axis, rx, ry);
  }
  if (side) ry.add(0.0);
  TrajectoryCanvas canvas(rx.lo, rx.hi, ry.lo, ry.hi);
  const Rgb obstacle{190, 190, 190}, ground{150, 120, 90};
  const bool buildings = drawOverlayTrajectories(canvas, sessions, axis, side, obstacle, ground);
  int out_w = 0, out_h = 0;
  const auto img = renderImagePlot(
      overlayTitle(sessions, keys,
                   side ? "trajectories from the side (x-z)" : "trajectories from above (x-y)"),
      canvas.rgb, canvas.w, canvas.h, 1, canvas.x_lo, canvas.x_hi, canvas.y_lo, canvas.y_hi,
      "x [m] (world ENU, east)", side ? "z [m] (up)" : "y [m] (north)",
      overlayBar(
          labels, canvas.h, side, buildings,
          std::any_of(sessions.front().scenario.obstacles.begin(), sessions.front().scenario.obstacles.end(),
                      [](const auto& b) { return !b.moving(); }),
          obstacle, ground),
      out_w, out_h);
  writeRgbPng(path, img, out_w, out_h);
}

}  // namespace

std::vector<std::string> sessionLabels(const std::vector<recordings::Session>& sessions) {
  std::vector<std::map<std::string, std::string>> attrs;
  for (const auto& s : sessions) attrs.push_back(attributes(s));
  const auto keys = overridesFirst(differingKeys(attrs), sessions);
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < sessions.size(); ++k) {
    std::vector<std::string> parts;
    for (const auto& key : keys) {
      if (parts.size() == 4) {
        parts.push_back("+" + std::to_string(keys.size() - 4) + " more");
        break;
      }
      parts.push_back(key + "=" + (attrs[k].count(key) ? attrs[k].at(key) : "(none)"));
    }
    labels.push_back(parts.empty() ? "session " + std::to_string(k + 1) : join(parts, ", "));
  }
  return labels;
}

namespace {

// The master time axis: the longest session's frames.
std::vector<double> masterTime(const std::vector<recordings::Session>& sessions) {
  std::size_t longest = 0;
  for (std::size_t k = 0; k < sessions.size(); ++k)
    if (!sessions[k].frames.empty() && (sessions[longest].frames.empty() ||
                                        sessions[k].frames.back().t_s > sessions[longest].frames.back().t_s))
      longest = k;
  std::vector<double> t;
  for (const auto& f : sessions[longest].frames) t.push_back(f.t_s);
  return t;
}

// A quantity of the flight overlay: its panel title, y label and value per frame.
struct Quantity {
  const char* title;
  const char* y_label;
  double (*get)(const recordings::Frame&);
};

const Quantity kQuantities[] = {
    {"repulsive force F_rep_B x (eq 13, body forward)", "F_x [field units]",
     [](const recordings::Frame& f) { return f.F_rep_B.x(); }},
    {"pitch flown (total command; + nose down)", "pitch [deg]",
     [](const recordings::Frame& f) { return f.total.pitch_rad * kRadToDeg; }},
    {"thrust flown (total command)", "thrust [N]",
     [](const recordings::Frame& f) { return f.total.thrust_n; }},
    {"clearance: vehicle hull to the nearest obstacle surface", "clearance [m]",
     [](const recordings::Frame& f) { return f.clearance_m.value_or(std::nan("")); }},
    {"position x (world ENU, east)", "x [m]", [](const recordings::Frame& f) { return f.p_WB.x(); }},
    {"position z (up)", "z [m]", [](const recordings::Frame& f) { return f.p_WB.z(); }},
};

// One quantity over the master time axis, a series and the impact marks per session in its colour (labelled
// on the first panel), fitted with a margin; the force (first) clipped at 3 F_max so an eq 3 "infinite" force
// does not flatten the rest.
PlotPanel overlayPanel(const Quantity& q, const std::vector<recordings::Session>& sessions,
                       const std::vector<std::string>& labels, const std::vector<double>& t, bool first) {
  PlotPanel p{q.title, {}, 0.0, 0.0, {}, q.y_label};
  for (std::size_t k = 0; k < sessions.size(); ++k) {
    const auto idx = sampleIndex(sessions[k], t);
    PlotSeries series{labels[k], std::vector<double>(t.size(), std::nan("")), colourOf(k)};
    for (std::size_t i = 0; i < t.size(); ++i)
      if (idx[i] != std::numeric_limits<std::size_t>::max()) series.y[i] = q.get(sessions[k].frames[idx[i]]);
    p.series.push_back(std::move(series));
    for (auto m : impactMarks(sessions[k], first)) {
      m.rgb = colourOf(k);
      p.marks.push_back(m);
    }
  }
  ValueRange r = valuesOf(p);
  if (first) {
    const double cap = 3.0 * sessions.front().scenario.converter.f_max.maxCoeff();
    r.lo = std::max(r.lo, -cap), r.hi = std::min(r.hi, cap);
  }
  setPaddedRange(p, r, 1.0);
  return p;
}

}  // namespace

std::vector<std::string> writeOverlayFigures(const std::vector<recordings::Session>& sessions,
                                             const std::vector<std::string>& labels, const std::string& dir) {
  std::vector<std::map<std::string, std::string>> attrs;
  for (const auto& s : sessions) attrs.push_back(attributes(s));
  const auto keys = overridesFirst(differingKeys(attrs), sessions);
  const std::vector<double> t = masterTime(sessions);
  std::vector<PlotPanel> panels;
  for (const auto& q : kQuantities) panels.push_back(overlayPanel(q, sessions, labels, t, panels.empty()));
  const std::string flight = dir + "/overlay-flight.png", top = dir + "/overlay-trajectory-top.png",
                    side = dir + "/overlay-trajectory-side.png";
  const int width = 1300, panel_h = 150;
  const auto rgb =
      renderLinePlot(overlayTitle(sessions, keys, "flights overlaid"), t, panels, width, panel_h);
  writeRgbPng(flight, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
  writeOverlayTrajectory(sessions, labels, keys, top, false);
  writeOverlayTrajectory(sessions, labels, keys, side, true);
  return {flight, top, side};
}

}  // namespace pav::trainer

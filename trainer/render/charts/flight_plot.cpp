#include "trainer/render/charts/flight_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "trainer/render/charts/colour_map.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"
#include "trainer/render/charts/trajectory_canvas.hpp"
#include "trainer/world/city.hpp"

namespace pav::trainer {
namespace {

using Rgb = std::array<std::uint8_t, 3>;
constexpr Rgb kRed{214, 39, 40}, kGreen{44, 160, 44}, kBlue{31, 119, 180}, kPurple{148, 103, 189},
    kGrey{60, 60, 60}, kOrange{255, 127, 14};
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kGravity = 9.80665;

std::string fmt(const char* pattern, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, pattern, v);
  return buf;
}

// The panels of flightPanels, in order.
enum FlightPanel : std::size_t { kForce, kAttitude, kThrust, kDistance, kLateral, kForward };

// Padded by a tenth of the span (at least `min_span` wide) on both sides, so no line hides under the frame.
void fitPadded(PlotPanel& p, double min_span, bool from_zero) {
  ValueRange r = valuesOf(p);
  if (from_zero) r.add(0.0);
  setPaddedRange(p, r, min_span);
}

// The static boxes' extents, for where the vehicle is relative to them (a moving obstacle has none fixed):
// their tops on the lateral panel, their near and far faces on the forward one.
void addObstacleGuides(const recordings::Scenario& sc, PlotPanel& lateral, PlotPanel& forward) {
  lateral.guides.clear();
  forward.guides.clear();
  for (const auto& ob : sc.obstacles) {
    if (ob.moving()) continue;
    const double top = ob.center_W.z() + 0.5 * ob.size_m.z();
    const double near = ob.center_W.x() - 0.5 * ob.size_m.x(), far = ob.center_W.x() + 0.5 * ob.size_m.x();
    const bool first = lateral.guides.empty();
    lateral.guides.push_back({top, first ? fmt("top z = %g m", top) : ""});
    forward.guides.push_back({near, first ? fmt("faces x = %g", near) + fmt(", %g m", far) : ""});
    forward.guides.push_back({far, ""});
  }
}

}  // namespace

std::vector<PlotPanel> flightPanels(const recordings::Scenario&) {
  PlotPanel force{
      "repulsive force F_rep_B (eq 13), body FLU (x forward, y left, z up)", {}, 0, 0, {}, "F [field units]"};
  PlotPanel attitude{
      "roll and pitch commands (+roll: right side down, +pitch: nose down)", {}, 0, 0, {}, "angle [deg]"};
  PlotPanel thrust{"collective thrust command", {}, 0, 0, {}, "thrust [N]"};
  PlotPanel distance{
      "distance: vehicle hull to the nearest obstacle surface; vehicle centre to the nearest cloud point",
      {},
      0,
      0,
      {},
      "distance [m]"};
  PlotPanel lateral{
      "position p_WB, world ENU: lateral y and height z (dashed: the top of each static obstacle)",
      {},
      0,
      0,
      {},
      "y, z [m]"};
  PlotPanel forward{
      "position p_WB, world ENU: forward x (dashed: the near and far faces of each static obstacle)",
      {},
      0,
      0,
      {},
      "x [m]"};

  force.series = {{"F_x", {}, kRed}, {"F_y", {}, kGreen}, {"F_z", {}, kBlue}};
  attitude.series = {{"roll, assist", {}, kRed},
                     {"pitch, assist", {}, kBlue},
                     {"roll, pilot", {}, kRed, true},
                     {"pitch, pilot", {}, kBlue, true}};
  thrust.series = {{"thrust, assist", {}, kOrange}, {"thrust, pilot", {}, kOrange, true}};
  distance.series = {{"clearance (hull)", {}, kGrey}, {"nearest point (centre)", {}, kPurple}};
  lateral.series = {{"y", {}, kGreen}, {"z", {}, kBlue}};
  forward.series = {{"x", {}, kRed}};
  return {force, attitude, thrust, distance, lateral, forward};
}

void appendFlightFrame(std::vector<PlotPanel>& p, const recordings::Frame& f) {
  const auto add = [&](FlightPanel panel, std::size_t series, double v) {
    p[panel].series[series].y.push_back(v);
  };
  for (std::size_t k = 0; k < 3; ++k) add(kForce, k, f.F_rep_B[static_cast<Eigen::Index>(k)]);
  add(kAttitude, 0, f.avoidance.roll_rad * kRadToDeg);
  add(kAttitude, 1, f.avoidance.pitch_rad * kRadToDeg);
  add(kAttitude, 2, f.pilot.roll_rad * kRadToDeg);
  add(kAttitude, 3, f.pilot.pitch_rad * kRadToDeg);
  add(kThrust, 0, f.avoidance.thrust_n);
  add(kThrust, 1, f.pilot.thrust_n);
  add(kDistance, 0, f.clearance_m.value_or(std::nan("")));
  add(kDistance, 1, f.closest_point_m.value_or(std::nan("")));
  add(kLateral, 0, f.p_WB.y());
  add(kLateral, 1, f.p_WB.z());
  add(kForward, 0, f.p_WB.x());
}

void fitFlightPanels(std::vector<PlotPanel>& p, const recordings::Scenario& sc) {
  auto& force = p[kForce];
  auto& attitude = p[kAttitude];
  auto& thrust = p[kThrust];
  auto& distance = p[kDistance];
  // Forces: F_max always in view; an eq 3 "infinite" force (1e7 and more) is clipped rather than flattening
  // the rest.
  const double f_max = sc.converter.f_max.maxCoeff();
  const double f_span = 1.1 * std::max(f_max, std::min(maxAbs(force), 3.0 * f_max));
  force.y_min = -f_span;
  force.y_max = f_span;
  force.guides = {{f_max, "+-F_max (cap)"}, {-f_max, ""}};

  const double a_span = 1.1 * std::max(5.0, maxAbs(attitude));
  attitude.y_min = -a_span;
  attitude.y_max = a_span;

  const double hover_n = sc.vehicle.mass_kg * kGravity;
  thrust.guides = {{hover_n, fmt("hover m g = %.1f N", hover_n)}};
  fitPadded(thrust, 1.0, true);

  distance.guides = {{sc.field.r_soi_m, fmt("r_soi = %g m", sc.field.r_soi_m)}};
  fitPadded(distance, 1.0, true);

  addObstacleGuides(sc, p[kLateral], p[kForward]);
  fitPadded(p[kLateral], 1.0, false);
  fitPadded(p[kForward], 1.0, true);
}

std::string assistText(const recordings::Scenario& sc) {
  if (!sc.assist) return "assist off";
  return sc.assist_mode == avoidance::AssistMode::kImproved ? "assist on (improved)" : "assist on (paper)";
}

std::string whatIfText(const recordings::Session& s) {
  if (s.overrides.empty()) return "";
  std::string out = s.what_if == "open_loop" ? "open-loop what-if " : "what-if ";
  for (std::size_t k = 0; k < s.overrides.size(); ++k) out += (k ? ", " : "") + s.overrides[k];
  return out;
}

std::string flightTitle(const recordings::Session& s) {
  const auto& sc = s.scenario;
  const std::string what_if = whatIfText(s);
  return sc.name + " (" + s.sensor + " sensor, " + assistText(sc) + ", seed " + std::to_string(sc.seed) +
         ", pilot " + s.pilot + ")" + (what_if.empty() ? "" : "; " + what_if);
}

std::vector<PlotMark> impactMarks(const recordings::Session& s, bool labelled) {
  std::vector<PlotMark> marks;
  for (const auto& e : s.events) {
    if (!e.impact) continue;
    const bool ground = e.type == recordings::events::kGroundContact;
    marks.push_back({e.t_s,
                     labelled ? (ground ? "ground" : "impact") + fmt(" %.2f m/s", e.impact->speed_mps) : "",
                     kRed, ground ? "ground contacts" : "impacts", e.impact->speed_mps, "m/s"});
  }
  return marks;
}

std::vector<PlotMark> eventMarks(const recordings::Session& s, bool labelled) {
  // An impact red with its closing speed (impactMarks), every other event in a colour of its type.
  const Rgb palette[] = {kGreen, kBlue, kPurple, kOrange, kGrey};
  std::vector<std::string> types;
  std::vector<PlotMark> marks;
  for (const auto& e : s.events) {
    if (e.impact) continue;
    auto it = std::find(types.begin(), types.end(), e.type);
    if (it == types.end()) it = types.insert(types.end(), e.type);
    marks.push_back(
        {e.t_s, labelled ? e.type : "", palette[static_cast<std::size_t>(it - types.begin()) % 5], e.type});
  }
  const auto impacts = impactMarks(s, labelled);
  marks.insert(marks.end(), impacts.begin(), impacts.end());
  return marks;
}

void writeFlightPlot(const recordings::Session& s, const std::string& png_path) {
  std::vector<double> t;
  auto panels = flightPanels(s.scenario);
  for (const auto& f : s.frames) {
    t.push_back(f.t_s);
    appendFlightFrame(panels, f);
  }
  fitFlightPanels(panels, s.scenario);
  // Events: a labelled line across every panel (the labels in the top one), impacts red with their speed.
  for (std::size_t k = 0; k < panels.size(); ++k) panels[k].marks = eventMarks(s, k == 0);
  const int width = 1100, panel_h = 140;
  const auto rgb = renderLinePlot(flightTitle(s), t, panels, width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

namespace {

constexpr Rgb kObstacleGrey{170, 170, 170}, kGroundBrown{120, 90, 60}, kStart{44, 160, 44};

// The start as a filled square, an impact as a cross, each 11 px across.
void markPoint(TrajectoryCanvas& canvas, const Eigen::Vector3d& p, int axis, const Rgb& c, bool cross) {
  const int x = canvas.px(p.x()), y = canvas.py(p[axis]);
  for (int d = -5; d <= 5; ++d) {
    if (cross) {
      canvas.put(x + d, y + d, c), canvas.put(x + d, y - d, c);
      canvas.put(x + d + 1, y + d, c), canvas.put(x + d + 1, y - d, c);
    } else {
      for (int e = -5; e <= 5; ++e) canvas.put(x + d, y + e, c);
    }
  }
}

// The session's obstacles, the ground (from the side), the path coloured by time, the start and the impacts.
// Returns the number of impacts.
int drawTrajectory(TrajectoryCanvas& canvas, const recordings::Session& s, int axis, bool side,
                   double t_end) {
  for (const auto& b : s.scenario.obstacles) canvas.fillObstacle(b, axis, kObstacleGrey);
  if (side) canvas.fillGround(kGroundBrown);
  for (std::size_t i = 1; i < s.frames.size(); ++i)
    canvas.segment(s.frames[i - 1].p_WB, s.frames[i].p_WB, axis, viridis(s.frames[i].t_s / t_end));
  if (!s.frames.empty()) markPoint(canvas, s.frames.front().p_WB, axis, kStart, false);
  int impacts = 0;
  for (const auto& e : s.events) {
    if (!e.impact) continue;
    markPoint(canvas, e.impact->p_W, axis, kRed, true);
    ++impacts;
  }
  return impacts;
}

// Time along viridis (t [s]), then a swatch for each thing drawn.
ColourBar trajectoryBar(const recordings::Scenario& sc, double t_end, int impacts, bool side,
                        bool buildings) {
  ColourBar bar;
  bar.label = "t [s]";
  for (int k = 0; k < 256; ++k) bar.ramp.push_back(viridis(k / 255.0));
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) bar.ticks.emplace_back(f, fmt("%.3g", f * t_end));
  const bool any_moving =
      std::any_of(sc.obstacles.begin(), sc.obstacles.end(), [](const auto& b) { return b.moving(); });
  if (!sc.obstacles.empty())
    bar.swatches.emplace_back(kObstacleGrey, any_moving ? "obstacle (moving ones: at t = 0)" : "obstacle");
  bar.swatches.emplace_back(kStart, "start");
  if (impacts > 0) bar.swatches.emplace_back(kRed, "impact (" + std::to_string(impacts) + ")");
  if (buildings) bar.swatches.emplace_back(Rgb{150, 150, 150}, buildingLegend(side));
  if (side) bar.swatches.emplace_back(kGroundBrown, "ground z = 0");
  return bar;
}

}  // namespace

void writeTrajectoryFigure(const recordings::Session& s, const std::string& png_path, bool side) {
  const auto& sc = s.scenario;
  const int axis = side ? 2 : 1;  // the plot's vertical axis: z (side) or y (top)
  ValueRange rx, ry;
  for (const auto& f : s.frames) rx.add(f.p_WB.x()), ry.add(f.p_WB[axis]);
  for (const auto& b : sc.obstacles) addExtent(b, axis, rx, ry);
  if (side) ry.add(0.0);  // the ground in view
  TrajectoryCanvas canvas(rx.lo, rx.hi, ry.lo, ry.hi);
  const double t_end = s.frames.empty() ? 1.0 : std::max(s.frames.back().t_s, 1e-9);
  std::vector<Eigen::Vector3d> path;
  for (const auto& f : s.frames) path.push_back(f.p_WB);
  const bool buildings = canvas.fillBuildings(sc, side, path) > 0;
  const int impacts = drawTrajectory(canvas, s, axis, side, t_end);
  const std::string title = sc.name + ": trajectory from " + (side ? "the side (x-z)" : "above (x-y)") +
                            ", " + s.summary.outcome + ", " + assistText(sc) +
                            (s.overrides.empty() ? "" : "; " + whatIfText(s));
  int out_w = 0, out_h = 0;
  const auto img =
      renderImagePlot(title, canvas.rgb, canvas.w, canvas.h, 1, canvas.x_lo, canvas.x_hi, canvas.y_lo,
                      canvas.y_hi, "x [m] (world ENU, east)", side ? "z [m] (up)" : "y [m] (north)",
                      trajectoryBar(sc, t_end, impacts, side, buildings), out_w, out_h);
  writeRgbPng(png_path, img, out_w, out_h);
}

std::vector<PlotPanel> commandPanels() {
  PlotPanel roll{"roll command", {}, 0, 0, {}, "roll [deg]"};
  PlotPanel pitch{"pitch command (+ nose down)", {}, 0, 0, {}, "pitch [deg]"};
  PlotPanel thrust{"thrust command", {}, 0, 0, {}, "thrust [N]"};
  for (auto* p : {&roll, &pitch, &thrust}) {
    p->series = {{"pilot", {}, kBlue, true}, {"assist", {}, kRed}, {"total (flown)", {}, kGrey}};
  }
  return {roll, pitch, thrust};
}

void appendCommandFrame(std::vector<PlotPanel>& p, const recordings::Frame& f) {
  const vehicle::Command* c[3] = {&f.pilot, &f.avoidance, &f.total};
  for (std::size_t k = 0; k < 3; ++k) {
    p[0].series[k].y.push_back(c[k]->roll_rad * kRadToDeg);
    p[1].series[k].y.push_back(c[k]->pitch_rad * kRadToDeg);
    p[2].series[k].y.push_back(c[k]->thrust_n);
  }
}

void fitCommandPanels(std::vector<PlotPanel>& p, const recordings::Scenario& sc) {
  const double hover_n = sc.vehicle.mass_kg * kGravity;
  p[2].guides = {{hover_n, fmt("hover m g = %.1f N", hover_n)}};
  fitPadded(p[0], 5.0, true);
  fitPadded(p[1], 5.0, true);
  fitPadded(p[2], 5.0, true);
}

void writeCommandsPlot(const recordings::Session& s, const std::string& png_path) {
  std::vector<double> t;
  auto cmd = commandPanels();
  for (const auto& f : s.frames) {
    t.push_back(f.t_s);
    appendCommandFrame(cmd, f);
  }
  fitCommandPanels(cmd, s.scenario);
  // Events: labelled vertical lines across the three panels (impacts red), the labels in the top one.
  for (std::size_t p = 0; p < cmd.size(); ++p) cmd[p].marks = eventMarks(s, p == 0);
  const int width = 1100, panel_h = 160;
  const std::string what_if = whatIfText(s);
  const std::string title = s.scenario.name + ": pilot, assist and total commands (" + s.summary.outcome +
                            ", " + assistText(s.scenario) + ", " + std::to_string(s.events.size()) +
                            " events)" + (what_if.empty() ? "" : "; " + what_if);
  const auto rgb = renderLinePlot(title, t, cmd, width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

std::vector<std::string> writeSessionFigures(const recordings::Session& s, const std::string& dir) {
  const std::string top = dir + "/trajectory-top.png", side = dir + "/trajectory-side.png",
                    flight = dir + "/flight.png", commands = dir + "/commands.png";
  writeTrajectoryFigure(s, top, false);
  writeTrajectoryFigure(s, side, true);
  writeFlightPlot(s, flight);
  writeCommandsPlot(s, commands);
  return {top, side, flight, commands};
}

}  // namespace pav::trainer

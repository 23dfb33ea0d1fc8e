#include "trainer/render/flight_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "avoidance/perception_plot.hpp"
#include "trainer/render/heatmap.hpp"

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

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const avoidance::PlotPanel& p) {
    for (const auto& s : p.series) {
      for (double v : s.y) add(v);
    }
    for (const auto& g : p.guides) add(g.y);
  }
};

double maxAbs(const avoidance::PlotPanel& p) {
  double m = 0.0;
  for (const auto& s : p.series) {
    for (double v : s.y) {
      if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
  }
  return m;
}

// Padded by a tenth of the span (at least `min_span` wide) on both sides, so no line hides under the frame.
void fitPadded(avoidance::PlotPanel& p, double min_span, bool from_zero) {
  Range r;
  r.add(p);
  if (from_zero) r.add(0.0);
  if (!(r.hi >= r.lo)) r = {0.0, 1.0};
  const double mid = 0.5 * (r.lo + r.hi), half = 0.5 * std::max(r.hi - r.lo, min_span);
  p.y_min = mid - 1.1 * half;
  p.y_max = mid + 1.1 * half;
}

}  // namespace

std::vector<avoidance::PlotPanel> flightPanels(const recordings::Scenario&) {
  avoidance::PlotPanel force{
      "repulsive force F_rep_B (eq 13), body FLU (x forward, y left, z up)", {}, 0, 0, {}, "F [field units]"};
  avoidance::PlotPanel attitude{
      "roll and pitch commands (+roll: right side down, +pitch: nose down)", {}, 0, 0, {}, "angle [deg]"};
  avoidance::PlotPanel thrust{"collective thrust command", {}, 0, 0, {}, "thrust [N]"};
  avoidance::PlotPanel distance{
      "distance: vehicle hull to the nearest obstacle surface; vehicle centre to the nearest cloud point",
      {},
      0,
      0,
      {},
      "distance [m]"};
  avoidance::PlotPanel lateral{
      "position p_WB, world ENU: lateral y and height z (dashed: the top of each static obstacle)",
      {},
      0,
      0,
      {},
      "y, z [m]"};
  avoidance::PlotPanel forward{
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

void appendFlightFrame(std::vector<avoidance::PlotPanel>& p, const recordings::Frame& f) {
  auto& force = p[0];
  auto& attitude = p[1];
  auto& thrust = p[2];
  auto& distance = p[3];
  auto& lateral = p[4];
  auto& forward = p[5];
  for (int k = 0; k < 3; ++k) force.series[static_cast<std::size_t>(k)].y.push_back(f.F_rep_B[k]);
  attitude.series[0].y.push_back(f.avoidance.roll_rad * kRadToDeg);
  attitude.series[1].y.push_back(f.avoidance.pitch_rad * kRadToDeg);
  attitude.series[2].y.push_back(f.pilot.roll_rad * kRadToDeg);
  attitude.series[3].y.push_back(f.pilot.pitch_rad * kRadToDeg);
  thrust.series[0].y.push_back(f.avoidance.thrust_n);
  thrust.series[1].y.push_back(f.pilot.thrust_n);
  distance.series[0].y.push_back(f.clearance_m.value_or(std::nan("")));
  distance.series[1].y.push_back(f.closest_point_m.value_or(std::nan("")));
  lateral.series[0].y.push_back(f.p_WB.y());
  lateral.series[1].y.push_back(f.p_WB.z());
  forward.series[0].y.push_back(f.p_WB.x());
}

void fitFlightPanels(std::vector<avoidance::PlotPanel>& p, const recordings::Scenario& sc) {
  auto& force = p[0];
  auto& attitude = p[1];
  auto& thrust = p[2];
  auto& distance = p[3];
  auto& lateral = p[4];
  auto& forward = p[5];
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

  // The static boxes' extents, for where the vehicle is relative to them (a moving obstacle has none fixed).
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
  fitPadded(lateral, 1.0, false);
  fitPadded(forward, 1.0, true);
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

std::vector<avoidance::PlotMark> impactMarks(const recordings::Session& s, bool labelled) {
  std::vector<avoidance::PlotMark> marks;
  for (const auto& e : s.events) {
    if (!e.impact) continue;
    const std::string what = e.type == recordings::events::kGroundContact ? "ground" : "impact";
    marks.push_back({e.t_s, labelled ? what + fmt(" %.2f m/s", e.impact->speed_mps) : "", kRed});
  }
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
  // Impacts: a red line across every panel, labelled with the closing speed in the top one.
  for (std::size_t k = 0; k < panels.size(); ++k) panels[k].marks = impactMarks(s, k == 0);
  const int width = 1100, panel_h = 140;
  const auto rgb = avoidance::renderLinePlot(flightTitle(s), t, panels, width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

namespace {

// Time along a blue-to-yellow ramp (viridis stops): monotone in lightness, distinct from the grey obstacles.
Rgb timeColour(double f) {
  static constexpr double kStops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  f = std::clamp(f, 0.0, 1.0) * 4.0;
  const int i = std::min(static_cast<int>(f), 3);
  const double u = f - i;
  Rgb out;
  for (int k = 0; k < 3; ++k) {
    out[static_cast<std::size_t>(k)] =
        static_cast<std::uint8_t>(std::lround(kStops[i][k] + u * (kStops[i + 1][k] - kStops[i][k])));
  }
  return out;
}

}  // namespace

TrajectoryCanvas::TrajectoryCanvas(double x_min, double x_max, double y_min, double y_max)
    : x_lo(x_min), x_hi(x_max), y_lo(y_min), y_hi(y_max) {
  if (!(x_hi >= x_lo)) x_lo = 0.0, x_hi = 1.0;
  if (!(y_hi >= y_lo)) y_lo = 0.0, y_hi = 1.0;
  // Equal scales on both axes (a metre is a metre), padded by 5 % and at least 2 m tall.
  const double pad = 0.05 * std::max(x_hi - x_lo, 1.0);
  x_lo -= pad, x_hi += pad;
  const double y_span = std::max({y_hi - y_lo + 2.0 * pad, 2.0, 0.25 * (x_hi - x_lo)});
  const double y_mid = 0.5 * (y_lo + y_hi);
  y_lo = y_mid - 0.5 * y_span, y_hi = y_mid + 0.5 * y_span;
  h = std::clamp(static_cast<int>(std::lround(w * (y_hi - y_lo) / (x_hi - x_lo))), 120, 800);
  sx = w / (x_hi - x_lo), sy = h / (y_hi - y_lo);
  rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 250);
}

int TrajectoryCanvas::px(double x) const {
  return static_cast<int>(std::lround((x - x_lo) * sx));
}
int TrajectoryCanvas::py(double y) const {
  return static_cast<int>(std::lround((y_hi - y) * sy));
}

void TrajectoryCanvas::put(int x, int y, const std::array<std::uint8_t, 3>& c) {
  if (x < 0 || y < 0 || x >= w || y >= h) return;
  std::copy(c.begin(), c.end(), rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * w + x));
}

void TrajectoryCanvas::fill(double x0, double x1, double y0, double y1,
                            const std::array<std::uint8_t, 3>& c) {
  for (int y = py(std::max(y0, y1)); y <= py(std::min(y0, y1)); ++y)
    for (int x = px(std::min(x0, x1)); x <= px(std::max(x0, x1)); ++x) put(x, y, c);
}

void writeTrajectoryFigure(const recordings::Session& s, const std::string& png_path, bool side) {
  const auto& sc = s.scenario;
  const int axis = side ? 2 : 1;  // the plot's vertical axis: z (side) or y (top)
  Range rx, ry;
  for (const auto& f : s.frames) rx.add(f.p_WB.x()), ry.add(f.p_WB[axis]);
  for (const auto& b : sc.obstacles) {
    rx.add(b.center_W.x() - 0.5 * b.size_m.x()), rx.add(b.center_W.x() + 0.5 * b.size_m.x());
    ry.add(b.center_W[axis] - 0.5 * b.size_m[axis]), ry.add(b.center_W[axis] + 0.5 * b.size_m[axis]);
  }
  if (side) ry.add(0.0);  // the ground in view
  TrajectoryCanvas canvas(rx.lo, rx.hi, ry.lo, ry.hi);
  const auto put = [&](int x, int y, const Rgb& c) { canvas.put(x, y, c); };
  const auto px = [&](double x) { return canvas.px(x); };
  const auto py = [&](double y) { return canvas.py(y); };
  const double sx = canvas.sx, sy = canvas.sy;
  const int w = canvas.w, h = canvas.h;
  const Rgb obstacle{170, 170, 170}, ground{120, 90, 60};
  for (const auto& b : sc.obstacles) {
    canvas.fill(b.center_W.x() - 0.5 * b.size_m.x(), b.center_W.x() + 0.5 * b.size_m.x(),
                b.center_W[axis] - 0.5 * b.size_m[axis], b.center_W[axis] + 0.5 * b.size_m[axis], obstacle);
  }
  if (side) {
    for (int y = py(0.0); y < h; ++y)
      for (int x = 0; x < w; ++x) put(x, y, ground);
  }
  const double t_end = s.frames.empty() ? 1.0 : std::max(s.frames.back().t_s, 1e-9);
  for (std::size_t i = 1; i < s.frames.size(); ++i) {
    const auto& a = s.frames[i - 1].p_WB;
    const auto& b = s.frames[i].p_WB;
    const Rgb c = timeColour(s.frames[i].t_s / t_end);
    const int steps =
        std::max(1, static_cast<int>(std::hypot((b.x() - a.x()) * sx, (b[axis] - a[axis]) * sy)));
    for (int k = 0; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      const int x = px(a.x() + f * (b.x() - a.x())), y = py(a[axis] + f * (b[axis] - a[axis]));
      put(x, y, c), put(x, y + 1, c), put(x + 1, y, c);
    }
  }
  const Rgb start{44, 160, 44}, hit{214, 39, 40};
  const auto mark = [&](const Eigen::Vector3d& p, const Rgb& c, bool cross) {
    for (int d = -5; d <= 5; ++d) {
      if (cross) {
        put(px(p.x()) + d, py(p[axis]) + d, c), put(px(p.x()) + d, py(p[axis]) - d, c);
        put(px(p.x()) + d + 1, py(p[axis]) + d, c), put(px(p.x()) + d + 1, py(p[axis]) - d, c);
      } else {
        for (int e = -5; e <= 5; ++e) put(px(p.x()) + d, py(p[axis]) + e, c);
      }
    }
  };
  if (!s.frames.empty()) mark(s.frames.front().p_WB, start, false);
  int impacts = 0;
  for (const auto& e : s.events) {
    if (!e.impact) continue;
    mark(e.impact->p_W, hit, true);
    ++impacts;
  }
  avoidance::ColourBar bar;
  bar.label = "t [s]";
  for (int k = 0; k < 256; ++k) bar.ramp.push_back(timeColour(k / 255.0));
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) bar.ticks.emplace_back(f, fmt("%.3g", f * t_end));
  const bool any_moving =
      std::any_of(sc.obstacles.begin(), sc.obstacles.end(), [](const auto& b) { return b.moving(); });
  bar.swatches = {{obstacle, any_moving ? "obstacle (moving ones: at t = 0)" : "obstacle"}, {start, "start"}};
  if (impacts > 0) bar.swatches.emplace_back(hit, "impact (" + std::to_string(impacts) + ")");
  if (side) bar.swatches.emplace_back(ground, "ground z = 0");
  const std::string title = sc.name + ": trajectory from " + (side ? "the side (x-z)" : "above (x-y)") +
                            ", " + s.summary.outcome + ", " + assistText(sc) +
                            (s.overrides.empty() ? "" : "; " + whatIfText(s));
  int out_w = 0, out_h = 0;
  const auto img = avoidance::renderImagePlot(title, canvas.rgb, w, h, 1, canvas.x_lo, canvas.x_hi,
                                              canvas.y_lo, canvas.y_hi, "x [m] (world ENU, east)",
                                              side ? "z [m] (up)" : "y [m] (north)", bar, out_w, out_h);
  writeRgbPng(png_path, img, out_w, out_h);
}

std::vector<avoidance::PlotPanel> commandPanels() {
  avoidance::PlotPanel roll{"roll command", {}, 0, 0, {}, "roll [deg]"};
  avoidance::PlotPanel pitch{"pitch command (+ nose down)", {}, 0, 0, {}, "pitch [deg]"};
  avoidance::PlotPanel thrust{"thrust command", {}, 0, 0, {}, "thrust [N]"};
  for (auto* p : {&roll, &pitch, &thrust}) {
    p->series = {{"pilot", {}, kBlue, true}, {"assist", {}, kRed}, {"total (flown)", {}, kGrey}};
  }
  return {roll, pitch, thrust};
}

void appendCommandFrame(std::vector<avoidance::PlotPanel>& p, const recordings::Frame& f) {
  const vehicle::Command* c[3] = {&f.pilot, &f.avoidance, &f.total};
  for (std::size_t k = 0; k < 3; ++k) {
    p[0].series[k].y.push_back(c[k]->roll_rad * kRadToDeg);
    p[1].series[k].y.push_back(c[k]->pitch_rad * kRadToDeg);
    p[2].series[k].y.push_back(c[k]->thrust_n);
  }
}

void fitCommandPanels(std::vector<avoidance::PlotPanel>& p, const recordings::Scenario& sc) {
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
  const Rgb palette[] = {kGreen, kBlue, kPurple, kOrange, kGrey};
  std::vector<std::string> types;
  for (const auto& e : s.events) {
    if (std::find(types.begin(), types.end(), e.type) == types.end()) types.push_back(e.type);
  }
  for (const auto& e : s.events) {
    const auto k = static_cast<std::size_t>(std::find(types.begin(), types.end(), e.type) - types.begin());
    const Rgb c = e.impact ? kRed : palette[k % 5];
    for (std::size_t p = 0; p < cmd.size(); ++p) cmd[p].marks.push_back({e.t_s, p == 0 ? e.type : "", c});
  }
  const int width = 1100, panel_h = 160;
  const std::string what_if = whatIfText(s);
  const std::string title = s.scenario.name + ": pilot, assist and total commands (" + s.summary.outcome +
                            ", " + assistText(s.scenario) + ", " + std::to_string(s.events.size()) +
                            " events)" + (what_if.empty() ? "" : "; " + what_if);
  const auto rgb = avoidance::renderLinePlot(title, t, cmd, width, panel_h);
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

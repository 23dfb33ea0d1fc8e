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

void writeFlightPlot(const recordings::Session& s, const std::string& png_path) {
  const auto& sc = s.scenario;
  std::vector<double> t;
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

  for (const auto& f : s.frames) {
    t.push_back(f.t_s);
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

  const int width = 1100, panel_h = 140;
  std::string title = sc.name + " (" + s.sensor + " sensor, assist " + (sc.assist ? "on" : "off") +
                      ", seed " + std::to_string(sc.seed) + ", pilot " + s.pilot + ")";
  const auto rgb = avoidance::renderLinePlot(title, t, {force, attitude, thrust, distance, lateral, forward},
                                             width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

}  // namespace pav::trainer

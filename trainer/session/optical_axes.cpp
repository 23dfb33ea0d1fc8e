#include "trainer/session/optical_axes.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "avoidance/field.hpp"
#include "recordings/analysis/metrics.hpp"
#include "trainer/render/charts/heatmap.hpp"
#include "trainer/render/charts/line_plot.hpp"

namespace pav::trainer {

void OpticalAxes::afterControl(const TickContext&, const TickData& d, recordings::Frame& f, EventSink&) {
  f.F_rep_C = R_CB_ * d.cloud.force_total_B;
  const Eigen::Vector3d u_B(d.correction.pitch, -d.correction.roll,
                            d.correction.thrust);  // on the force axes
  f.control_C = R_CB_ * u_B;
}

recordings::Session runOpticalAxes(const recordings::Scenario& sc, const World& world, Sensor& sensor,
                                   std::span<SessionComponent* const> components, bool keep_frames) {
  TripodPlant plant(sc);
  OpticalAxes optical(sc.sensor.rig.R_BC());
  std::vector<SessionComponent*> all{&optical};
  all.insert(all.end(), components.begin(), components.end());
  SessionParts parts{sc, world, sensor, plant, nullptr, all};
  parts.keep_frames = keep_frames;
  return runSession(parts);
}

OpticalAxesStats opticalAxesStats(const recordings::Session& session) {
  OpticalAxesStats st;
  st.frames = session.frames.size();
  for (const auto& f : session.frames) {
    if (f.n_in_soi == 0 || !f.F_rep_C || !f.control_C) continue;
    const Eigen::Vector3d& F = *f.F_rep_C;
    const Eigen::Vector3d& u = *f.control_C;
    const bool first = st.frames_in_soi++ == 0;
    int dom = -1;
    double best = 0.0;
    for (int k = 0; k < 3; ++k) {
      AxisStats& a = st.axis[k];
      a.f_min = first ? F[k] : std::min(a.f_min, F[k]);
      a.f_max = first ? F[k] : std::max(a.f_max, F[k]);
      a.u_min = first ? u[k] : std::min(a.u_min, u[k]);
      a.u_max = first ? u[k] : std::max(a.u_max, u[k]);
      a.f_mean += F[k];
      a.u_mean += u[k];
      if (std::abs(u[k]) > best) {
        best = std::abs(u[k]);
        dom = k;
      } else if (std::abs(u[k]) == best && best > 0.0) {
        dom = -1;
      }
    }
    if (dom >= 0) st.axis[dom].dominant_share += 1.0;
  }
  if (st.frames_in_soi > 0) {
    for (auto& a : st.axis) {
      const auto n = static_cast<double>(st.frames_in_soi);
      a.f_mean /= n;
      a.u_mean /= n;
      a.dominant_share /= n;
    }
  }
  return st;
}

void writeOpticalAxesPlot(const recordings::Session& session, const std::string& png_path) {
  std::vector<double> t;
  trainer::PlotPanel force{
      "repulsive force F_rep_C (eq 13), left camera optical frame (x right, y down, z forward)",
      {},
      0,
      0,
      {},
      "F [field units]"};
  trainer::PlotPanel control{"control input (|u| < dead-band zeroed)", {}, -1.05, 1.05, {}, "u (u_max = 1)"};
  trainer::PlotPanel range{"nearest cloud point (camera centre)", {}, 0.0, 0.0, {}, "distance [m]"};
  const std::array<std::array<std::uint8_t, 3>, 3> colours{{{214, 39, 40}, {44, 160, 44}, {31, 119, 180}}};
  const char* f_names[3] = {"F_x", "F_y", "F_z"};
  const char* u_names[3] = {"u_x roll", "u_y -thrust", "u_z pitch"};
  for (int k = 0; k < 3; ++k) {
    force.series.push_back({f_names[k], {}, colours[static_cast<std::size_t>(k)]});
    control.series.push_back({u_names[k], {}, colours[static_cast<std::size_t>(k)]});
  }
  range.series.push_back({"nearest", {}, {90, 90, 90}});
  const double db = session.scenario.converter.deadband;
  if (db > 0) control.guides = {{db, "+-dead-band"}, {-db, ""}};
  const double f_max = session.scenario.converter.f_max.maxCoeff();
  force.guides = {{f_max, "+-F_max (cap)"}, {-f_max, ""}};
  const double r_soi = session.scenario.field.r_soi_m;
  range.guides = {{r_soi, "r_soi"}};
  double r_top = r_soi;
  for (const auto& f : session.frames) {
    t.push_back(f.t_s);
    const Eigen::Vector3d F = f.F_rep_C.value_or(Eigen::Vector3d::Constant(std::nan("")));
    const Eigen::Vector3d u = f.control_C.value_or(Eigen::Vector3d::Constant(std::nan("")));
    for (std::size_t k = 0; k < 3; ++k) {
      force.series[k].y.push_back(F[static_cast<int>(k)]);
      control.series[k].y.push_back(u[static_cast<int>(k)]);
    }
    const double d = f.closest_point_m.value_or(std::nan(""));
    range.series[0].y.push_back(d);
    if (std::isfinite(d)) r_top = std::max(r_top, d);
  }
  double f_top = f_max;  // F_max stays in view
  for (const auto& series : force.series) {
    for (double v : series.y) {
      if (std::isfinite(v)) f_top = std::max(f_top, std::abs(v));
    }
  }
  force.y_min = -1.1 * f_top;
  force.y_max = 1.1 * f_top;
  range.y_min = 0.0;
  range.y_max = std::min(1.2 * r_top, 4.0 * r_soi);
  const int width = 1100, panel_h = 220;
  const std::string title = session.scenario.name + " (" + session.sensor + " sensor)";
  const auto rgb = trainer::renderLinePlot(title, t, {force, control, range}, width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

}  // namespace pav::trainer

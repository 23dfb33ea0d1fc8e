#include "trainer/experiment.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "avoidance/field.hpp"
#include "avoidance/perception_plot.hpp"
#include "recordings/metrics.hpp"
#include "trainer/heatmap.hpp"

namespace pav::trainer {

Eigen::Vector3d opticalControl(const avoidance::ConverterParams& c, const Eigen::Vector3d& F_C) {
  constexpr int kBodyAxis[3] = {1, 2, 0};
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  if (!F_C.allFinite()) return u;
  for (int k = 0; k < 3; ++k) {
    const int b = kBodyAxis[k];
    const double f = std::clamp(F_C[k], -c.f_max[b], c.f_max[b]);
    const double v = f * c.u_max[b] / c.f_max[b];
    u[k] = std::abs(v) < c.deadband ? 0.0 : v;
  }
  return u;
}

recordings::Session runExperiment(const recordings::Scenario& sc, const World& world, Sensor& sensor,
                                  const Eigen::Matrix3d& R_BC, const LoopOptions& options) {
  recordings::Session session;
  session.scenario = sc;
  session.sensor = sensor.name();
  session.pilot = kExperimentPilot;
  vehicle::VehicleState s;  // on a tripod: level, still, heading +x
  s.p_WB = sc.initial_position_W;
  const Eigen::Matrix3d R_CB = R_BC.transpose();
  const double dt = 1.0 / sc.physics_hz;
  const std::int64_t ticks_per_control = sc.physics_hz / sc.control_hz;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(sc.duration_s * sc.physics_hz));
  bool in_soi = false, sensor_ok = true, aborted = false;
  const auto event = [&](std::int64_t tick, double t, std::string type, std::string detail) {
    session.events.push_back({tick, t, std::move(type), std::move(detail)});
    if (options.on_event) options.on_event(session.events.back());
  };
  for (std::int64_t tick = 0; tick <= n_ticks; tick += ticks_per_control) {
    const double t = static_cast<double>(tick) * dt;
    const SensorReading reading = sensor.read(tick, t, s);
    const avoidance::CloudField cloud = fieldOf(sc.field, reading, Eigen::Vector3d::Zero());  // on a tripod
    const auto correction = avoidance::convert(sc.converter, cloud.force_total_B);
    if (auto change = sensorChange(sensor_ok, reading)) event(tick, t, change->type, change->detail);
    if ((cloud.n_in_set > 0) != in_soi) {
      in_soi = !in_soi;
      event(tick, t, in_soi ? "soi_enter" : "soi_exit", std::to_string(cloud.n_in_set) + " points in the SOI");
    }
    recordings::Frame f;
    f.tick = tick;
    f.t_s = t;
    f.p_WB = s.p_WB;
    f.pilot = {};
    f.sensor_valid = reading.valid;
    f.avoidance = {correction.roll, correction.pitch, 0.0, correction.thrust};
    f.total = f.avoidance;  // what would be added to the pilot's command; nothing flies
    recordCloud(f, cloud, correction);
    if (const auto d = distanceToObstacles(world, t, s.p_WB)) f.clearance_m = *d;
    f.F_rep_C = R_CB * cloud.force_total_B;
    f.control_C = opticalControl(sc.converter, *f.F_rep_C);
    if (options.on_frame) options.on_frame(f);
    session.frames.push_back(f);
    if (options.should_stop && options.should_stop()) {
      aborted = true;
      break;
    }
    if (options.pace) options.pace(t);
  }
  session.summary = recordings::summarize(sc, session.frames, session.events, aborted ? "aborted" : "completed");
  return session;
}

ExperimentStats experimentStats(const recordings::Session& session) {
  ExperimentStats st;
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

void writeExperimentPlot(const recordings::Session& session, const std::string& png_path) {
  std::vector<double> t;
  avoidance::PlotPanel force{"repulsive force F_rep_C (eq 13), left camera optical frame (x right, y down, z forward)",
                             {}, 0, 0, {}, "F [field units]"};
  avoidance::PlotPanel control{"control input (|u| < dead-band zeroed)", {}, -1.05, 1.05, {}, "u (u_max = 1)"};
  avoidance::PlotPanel range{"nearest cloud point (camera centre)", {}, 0.0, 0.0, {}, "distance [m]"};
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
  const auto rgb = avoidance::renderLinePlot(title, t, {force, control, range}, width, panel_h);
  writeRgbPng(png_path, rgb, width, static_cast<int>(rgb.size() / (3 * static_cast<std::size_t>(width))));
}

}  // namespace pav::trainer

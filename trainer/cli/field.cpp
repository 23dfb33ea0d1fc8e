// pavtrainer field: the field on a case (per point potential and force, eq 13's total, the converter's
// control), or the potential over a body-frame plane (Figures 2 and 3).
#include "avoidance/field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "avoidance/converter.hpp"
#include "avoidance/potential_grid.hpp"
#include "recordings/json/field_case.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/render/charts/heatmap.hpp"

namespace pav::cli {
namespace {

using recordings::ConfigError;

struct FieldOptions {
  std::string input, output;
  bool grid = false;
  std::string plane = "xy";
  double extent_m = 0.0;  // 0: 1.2 (r_soi + r_m)
  int cells = 301;
  std::optional<double> approach_speed;
  bool linear = false;  // the grid PNG's colour scale: linear instead of log
  std::string csv, png;
};

avoidance::GridSpec gridSpec(const FieldOptions& g) {
  if (g.cells < 3 || g.cells > 4001) {
    throw ConfigError("(command line)", "--cells", std::to_string(g.cells), "must be in [3, 4001]");
  }
  if (!(std::isfinite(g.extent_m) && g.extent_m >= 0.0 && g.extent_m <= 1e6)) {
    std::ostringstream v;
    v << g.extent_m;
    throw ConfigError("(command line)", "--extent", v.str(), "must be in [0, 1e6] m (0: the default 1.2)");
  }
  if (g.plane != "xy" && g.plane != "xz")
    throw ConfigError("(command line)", "--grid", g.plane, "must be xy or xz");
  if (g.approach_speed && !(std::isfinite(*g.approach_speed) && *g.approach_speed >= 0)) {
    throw ConfigError("(command line)", "--approach-speed", std::to_string(*g.approach_speed),
                      "must be >= 0 m/s");
  }
  if (g.csv.empty() && g.png.empty())
    throw ConfigError("(command line)", "--csv/--png", "", "give at least one output");
  avoidance::GridSpec spec;
  spec.plane = g.plane == "xy" ? avoidance::GridSpec::Plane::kXY : avoidance::GridSpec::Plane::kXZ;
  spec.extent_m = g.extent_m;
  spec.cells = g.cells;
  spec.approach_speed_mps = g.approach_speed;
  return spec;
}

void writeGridCsv(const avoidance::PotentialGrid& grid, const FieldOptions& g) {
  const int n = grid.cells;
  std::ostringstream csv;
  csv.precision(17);
  csv << (g.plane == "xy" ? "x,y,potential\n" : "x,z,potential\n");
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double u = grid.potential[static_cast<std::size_t>(row * n + col)];
      csv << grid.a(col) << "," << grid.b(row) << ",";
      if (std::isinf(u)) {
        csv << "inf\n";  // inside the braking distance: eq 3's infinite branch
      } else {
        csv << u << "\n";
      }
    }
  }
  recordings::writeFileAtomically(g.csv, csv.str());
}

void writeGridPng(const recordings::FieldCase& c, const avoidance::PotentialGrid& grid,
                  const FieldOptions& g) {
  trainer::HeatmapFigure fig;
  char title[200];
  std::snprintf(
      title, sizeof title,
      "U of one point (eqs 3-4): mu %g, r_soi %g m, r_m %.3g m, FOV %g x %g deg; U > 0 while r - r_m "
      "< r_soi (eq 3): out to r_soi + r_m",
      c.field.mu, c.field.r_soi_m, grid.r_brake_m, c.field.fov_h_deg, c.field.fov_v_deg);
  fig.title = title;
  fig.x_label = "x_B of the point [m] (vehicle at 0, heading +x)";
  fig.y_label = g.plane == "xy" ? "y_B of the point [m]" : "z_B of the point [m]";
  fig.log_scale = !g.linear;
  fig.value_label = g.linear ? "potential U (linear colour scale)" : "potential U (log colour scale)";
  fig.x_min = fig.y_min = -grid.extent_m;
  fig.x_max = fig.y_max = grid.extent_m;
  char label[96];
  std::snprintf(label, sizeof label, "r_m = %.3g m (dashed)", grid.r_brake_m);
  if (grid.r_brake_m > 0) fig.circles.push_back({grid.r_brake_m, {255, 255, 255}, label});
  std::snprintf(label, sizeof label, "r_soi = %g m (dashed)", c.field.r_soi_m);
  fig.circles.push_back({c.field.r_soi_m, {120, 230, 120}, label});
  // Eq 3 measures the SOI from the braking distance (zero only where r - r_m >= r_soi): the field reaches
  // r_soi + r_m, past the r_soi circle.
  if (grid.r_brake_m > 0) {
    std::snprintf(label, sizeof label, "r_soi + r_m = %.3g m (dashed)", c.field.r_soi_m + grid.r_brake_m);
    fig.circles.push_back({c.field.r_soi_m + grid.r_brake_m, {255, 200, 60}, label});
  }
  // The vehicle at the origin; its velocity (the approach speed along +x, else the case's) as 2 s of travel.
  const Eigen::Vector3d v =
      g.approach_speed ? Eigen::Vector3d(*g.approach_speed, 0.0, 0.0) : c.vehicle_velocity_B;
  const double v_plane = g.plane == "xy" ? v.y() : v.z();
  std::snprintf(label, sizeof label, "vehicle, v %.3g m/s (2 s)", std::hypot(v.x(), v_plane));
  fig.velocity_label = label;
  fig.velocity_m = {2.0 * v.x(), 2.0 * v_plane};
  trainer::writeHeatmapFigure(g.png, grid.potential, grid.cells, grid.cells, grid.colour_max, fig);
}

int fieldGrid(const recordings::FieldCase& c, const FieldOptions& g) {
  const auto spec = gridSpec(g);
  checkFiles({{"--input", g.input}}, {{"--csv", g.csv, recordings::OutputKind::kDerived},
                                      {"--png", g.png, recordings::OutputKind::kDerived},
                                      {"--out", g.output, recordings::OutputKind::kDerived}});
  const auto grid = avoidance::potentialGrid(c.field, c.vehicle_velocity_B, spec);
  if (!g.csv.empty()) writeGridCsv(grid, g);
  if (!g.png.empty()) writeGridPng(c, grid, g);
  // An all-zero grid is a blank figure: say why rather than exit as if it showed something.
  const bool any =
      std::any_of(grid.potential.begin(), grid.potential.end(), [](double u) { return u != 0.0; });
  if (!any) {
    std::fprintf(
        stderr,
        "pavtrainer: warning: the potential is 0 in every cell (no point in the SOI and FOV approaches: "
        "a dynamic field at zero velocity? give --approach-speed)\n");
  }
  std::printf("grid %s, %d x %d cells over +-%.2f m, r_m %.3f m, colour scale to %.4g (99th percentile)\n",
              g.plane.c_str(), grid.cells, grid.cells, grid.extent_m, grid.r_brake_m, grid.colour_max);
  return 0;
}

int field(const FieldOptions& o) {
  checkFiles({{"--input", o.input}}, {{"--out", o.output, recordings::OutputKind::kDerived}});
  const auto c = recordings::loadFieldCase(o.input);
  if (o.grid) return fieldGrid(c, o);
  recordings::FieldResult res;
  for (std::size_t i = 0; i < c.points_B.size(); ++i) {
    const Eigen::Vector3d v_WP =
        c.point_velocities_B.empty() ? Eigen::Vector3d::Zero() : c.point_velocities_B[i];
    res.points.push_back(avoidance::pointField(c.field, c.points_B[i], c.vehicle_velocity_B, v_WP));
  }
  res.cloud = avoidance::aggregate(res.points);
  res.correction = avoidance::convert(c.converter, res.cloud.force_total_B);
  const std::string text = recordings::fieldResultJson(res);
  if (o.output.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    recordings::writeFileAtomically(o.output, text);
    std::printf(
        "n_in_soi %zu, force_total (%.6g, %.6g, %.6g), control [roll %.6g, pitch %.6g, thrust %.6g] -> %s\n",
        res.cloud.n_in_set, res.cloud.force_total_B.x(), res.cloud.force_total_B.y(),
        res.cloud.force_total_B.z(), res.correction.roll, res.correction.pitch, res.correction.thrust,
        o.output.c_str());
  }
  return 0;
}

}  // namespace

Command addFieldCommand(CLI::App& app) {
  auto o = std::make_shared<FieldOptions>();
  auto* c = app.add_subcommand("field", "evaluate the potential field on a case, or over a grid");
  c->add_option("--input", o->input, "case JSON: params, vehicle_velocity, points, point_velocities")
      ->required();
  addOutOption(*c, o->output, "result JSON (default: standard output)", "--output");
  c->add_option("--grid", o->plane, "grid mode: the body plane xy or xz")->each([o](const std::string&) {
    o->grid = true;
  });
  c->add_option("--extent", o->extent_m, "grid half-width [m] (default 1.2 (r_soi + r_m))");
  c->add_option("--cells", o->cells, "cells per side");
  c->add_flag("--linear", o->linear, "grid PNG: a linear colour scale (default: log)");
  c->add_option("--approach-speed", o->approach_speed,
                "vehicle heads at the point at this speed from every cell (uniform r_m, Fig. 2)");
  c->add_option("--csv", o->csv, "grid as CSV");
  c->add_option("--png", o->png, "grid as a PNG heat map");
  return {c, [o] { return field(*o); }};
}

}  // namespace pav::cli

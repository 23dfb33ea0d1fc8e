// Writes a grid of scalar values as a PNG heat map (libpng).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace pav::trainer {

/// values: row-major, width x height, row 0 at the top. 0 is drawn dark, larger values along a warm ramp on
/// a log scale up to vmax, +infinity in kInfiniteRgb. Throws std::runtime_error naming the path on failure.
void writeHeatmapPng(const std::string& path, const std::vector<double>& values, int width, int height,
                     double vmax);

/// A dashed circle about the origin drawn over a heat map figure (r_m, r_soi), with its legend entry.
struct HeatmapCircle {
  double radius_m = 1.0;
  std::array<unsigned char, 3> rgb{255, 255, 255};
  std::string label;
};

/// What a heat map figure says around its cells.
struct HeatmapFigure {
  std::string title;
  std::string x_label, y_label;                                 // with units
  std::string value_label;                                      // the colour bar's quantity
  double x_min = -1.0, x_max = 1.0, y_min = -1.0, y_max = 1.0;  // the cells' span (row 0 at y_max)
  bool log_scale = true;                                        // false: linear from 0 to vmax
  std::vector<HeatmapCircle> circles = {};                      // about (0, 0)
  // The vehicle at (0, 0) and its velocity as an arrow of velocity_m (its tip, in the plot's units), legend
  // velocity_label; no label: no vehicle drawn.
  std::string velocity_label = {};
  std::array<double, 2> velocity_m = {0.0, 0.0};
};

/// The colour of infinite cells (eq 3 inside r_m) in heat maps: a cyan no ramp colour comes near.
inline constexpr std::array<unsigned char, 3> kInfiniteRgb{0, 200, 220};

/// The heat map of writeHeatmapPng framed as a figure: title, axes with ticks, colour bar with its log-scale
/// ticks, swatches for 0 and infinity. Written atomically; throws std::runtime_error naming the path.
void writeHeatmapFigure(const std::string& path, const std::vector<double>& values, int width, int height,
                        double vmax, const HeatmapFigure& figure);

/// rgb: width x height x 3 bytes, row 0 at the top. Written atomically; throws std::runtime_error naming the
/// path.
void writeRgbPng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height);

}  // namespace pav::trainer

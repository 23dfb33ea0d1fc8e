// The field's potential over a body-frame plane through the vehicle: one obstacle point placed at each cell
// (the paper's Figures 2 and 3). Pure Eigen, no I/O.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "avoidance/field.hpp"

namespace pav::avoidance {

struct GridSpec {
  enum class Plane { kXY, kXZ };
  Plane plane = Plane::kXY;
  double extent_m = 0.0;  // half-width; 0: 1.2 (r_soi + r_brake)
  int cells = 301;        // per side
  // The vehicle heads straight at the point from every cell at this speed, so r_brake is uniform (Fig. 2);
  // none: the vehicle's velocity as given.
  std::optional<double> approach_speed_mps;
};

struct PotentialGrid {
  int cells = 0;
  double extent_m = 0.0;
  double r_brake_m = 0.0;  // eq 2's braking distance at the grid's speed
  std::vector<double>
      potential;            // row-major, row 0 at the top (+b), column 0 at the left (-a); inf inside r_brake
  double colour_max = 0.0;  // 99th percentile of the finite positive cells (0 when none)
  /// Body-frame coordinates of a cell: a along x, b along y (xy) or z (xz).
  double a(int col) const { return -extent_m + 2.0 * extent_m * col / (cells - 1); }
  double b(int row) const { return extent_m - 2.0 * extent_m * row / (cells - 1); }
};

/// Evaluates the grid (cells >= 3). v_WB_B: the vehicle's velocity when no approach speed is given.
PotentialGrid potentialGrid(const FieldParams& field, const Eigen::Vector3d& v_WB_B, const GridSpec& spec);

}  // namespace pav::avoidance

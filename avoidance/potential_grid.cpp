#include "avoidance/potential_grid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace pav::avoidance {

PotentialGrid potentialGrid(const FieldParams& field, const Eigen::Vector3d& v_WB_B, const GridSpec& spec) {
  assert(spec.cells >= 3);
  PotentialGrid g;
  const double speed = spec.approach_speed_mps.value_or(v_WB_B.norm());
  g.cells = spec.cells;
  g.r_brake_m = speed * speed / (2.0 * field.a_max_mps2);
  g.extent_m = spec.extent_m > 0 ? spec.extent_m : 1.2 * (field.r_soi_m + g.r_brake_m);
  const int n = g.cells;
  g.potential.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  std::vector<double> finite;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double a = g.a(col), b = g.b(row);
      const Eigen::Vector3d p =
          spec.plane == GridSpec::Plane::kXY ? Eigen::Vector3d(a, b, 0) : Eigen::Vector3d(a, 0, b);
      const Eigen::Vector3d v = spec.approach_speed_mps
                                    ? Eigen::Vector3d(p.norm() > 0 ? Eigen::Vector3d(speed * p.normalized())
                                                                   : Eigen::Vector3d::Zero())
                                    : v_WB_B;
      const double u = pointField(field, p, v).potential;
      g.potential[static_cast<std::size_t>(row * n + col)] = u;
      if (std::isfinite(u) && u > 0) finite.push_back(u);
    }
  }
  if (!finite.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(finite.size() * 99 / 100);
    std::nth_element(finite.begin(), finite.begin() + k, finite.end());
    g.colour_max = finite[static_cast<std::size_t>(k)];
  }
  return g;
}

}  // namespace pav::avoidance

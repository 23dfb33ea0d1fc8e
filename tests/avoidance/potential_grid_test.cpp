// The Figure 2/3 grid against eq 3's closed form (Figure 2's values) and a brute-force percentile.
#include "avoidance/potential_grid.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using pav::avoidance::FieldParams;
using pav::avoidance::GridSpec;

namespace {

FieldParams figure2() {
  FieldParams p;
  p.mu = 200.0;
  p.r_soi_m = 30.0;
  p.a_max_mps2 = 5.0;
  p.fov_h_deg = 360.0;
  p.fov_v_deg = 360.0;
  return p;
}

}  // namespace

TEST_CASE("potential grid: Figure 2's closed form at every cell, the percentile by sorting", "[unit]") {
  GridSpec spec;
  spec.cells = 41;
  spec.extent_m = 40.0;
  spec.approach_speed_mps = std::sqrt(50.0);  // r_brake = v^2 / (2 a) = 5 m, uniform
  const auto g = pav::avoidance::potentialGrid(figure2(), Eigen::Vector3d::Zero(), spec);
  REQUIRE(g.cells == 41);
  REQUIRE(g.potential.size() == 41u * 41u);
  CHECK(g.r_brake_m == Approx(5.0));
  CHECK(g.a(0) == -40.0);
  CHECK(g.a(40) == 40.0);
  CHECK(g.b(0) == 40.0);  // row 0 at the top
  std::vector<double> finite;
  for (int row = 0; row < g.cells; ++row) {
    for (int col = 0; col < g.cells; ++col) {
      const double r = std::hypot(g.a(col), g.b(row));
      const double u = g.potential[static_cast<std::size_t>(row * g.cells + col)];
      INFO("cell (" << g.a(col) << ", " << g.b(row) << ") r " << r);
      if (r == 0.0) continue;  // the point on the vehicle: no heading, no approach speed
      if (r <= 5.0) {
        CHECK(std::isinf(u));  // inside the braking distance
      } else if (r - 5.0 >= 30.0) {
        CHECK(u == 0.0);
      } else {
        CHECK(u == Approx(200.0 * (1.0 / (r - 5.0) - 1.0 / 30.0)));
        finite.push_back(u);
      }
    }
  }
  std::sort(finite.begin(), finite.end());
  CHECK(g.colour_max == finite[finite.size() * 99 / 100]);
}

TEST_CASE("potential grid: default extent 1.2 (r_soi + r_brake), xz plane symmetric about z = 0", "[unit]") {
  FieldParams p = figure2();
  p.r_soi_m = 5.0;
  GridSpec spec;
  spec.plane = GridSpec::Plane::kXZ;
  spec.cells = 21;
  const Eigen::Vector3d v(2.0, 0.0, 0.0);  // the vehicle's own velocity: r_brake 0.4 m
  const auto g = pav::avoidance::potentialGrid(p, v, spec);
  CHECK(g.extent_m == Approx(1.2 * (5.0 + 0.4)));
  for (int row = 0; row < g.cells; ++row) {
    for (int col = 0; col < g.cells; ++col) {
      const auto at = [&](int r) { return g.potential[static_cast<std::size_t>(r * g.cells + col)]; };
      const double up = at(row), down = at(g.cells - 1 - row);
      if (std::isinf(up))
        CHECK(std::isinf(down));
      else
        CHECK(up == Approx(down));
      const Eigen::Vector3d p_B(g.a(col), 0.0, g.b(row));
      CHECK(at(row) == pav::avoidance::pointField(p, p_B, v).potential);
    }
  }
}

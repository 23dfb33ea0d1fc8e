#include "trainer/world/city.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace pav::trainer {

double drawHeight(const recordings::HeightDistribution& h, double u1, double u2) {
  if (h.kind == recordings::HeightDistribution::Kind::kUniform) return h.min_m + (h.max_m - h.min_m) * u1;
  // Box-Muller from the two uniforms (1 - u1 in (0, 1]: the log is finite).
  const double z = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * core::kPi * u2);
  return std::clamp(h.median_m * std::exp(h.sigma * z), h.min_m, h.max_m);
}

std::vector<recordings::BuildingSpec> cityBuildings(const recordings::CitySpec& city) {
  std::vector<recordings::BuildingSpec> out = city.buildings;
  const auto& g = city.grid;
  if (!g.enabled()) return out;
  out.reserve(out.size() + static_cast<std::size_t>(g.blocks_x) * static_cast<std::size_t>(g.blocks_y));
  core::Rng rng(g.seed);
  const Eigen::Vector2d pitch = g.block_m + Eigen::Vector2d::Constant(g.street_m);
  int k = 0;
  for (int j = 0; j < g.blocks_y; ++j) {
    for (int i = 0; i < g.blocks_x; ++i, ++k) {
      // Three draws per block whether or not it is built, so one block's vacancy does not reshuffle the rest.
      const double vacant = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
      if (vacant < g.vacancy) continue;
      recordings::BuildingSpec b;
      b.id = g.first_id + k;
      b.center_W = g.origin_W + Eigen::Vector2d(i * pitch.x(), j * pitch.y()) + 0.5 * g.block_m;
      b.size_m = g.block_m;
      b.base_m = 0.0;
      b.top_m = drawHeight(g.height, u1, u2);
      out.push_back(b);
    }
  }
  return out;
}

void appendFacePoints(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing, bool with_bottom,
                      const Eigen::Vector3d& p, double range, std::vector<Eigen::Vector3d>& out) {
  const double r2 = range * range;
  for (int axis = 0; axis < 3; ++axis) {
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      if (axis == 2 && side == 0 && !with_bottom) continue;
      const double plane = side == 0 ? lo[axis] : hi[axis];
      // Only a face whose outside the vehicle is on can be seen.
      const double d = side == 0 ? plane - p[axis] : p[axis] - plane;
      if (!(d > 0.0) || d * d > r2) continue;
      const double rr = std::sqrt(r2 - d * d);
      const double lu = hi[ua] - lo[ua], lv = hi[va] - lo[va];
      const int nu = std::max(1, static_cast<int>(std::ceil(lu / spacing)));
      const int nv = std::max(1, static_cast<int>(std::ceil(lv / spacing)));
      const double su = lu / nu, sv = lv / nv;
      // The cells whose centres can be within rr of p's foot on the plane: a square, then the disc.
      // Clamped as doubles first: a far vehicle must not overflow the int.
      const auto cell = [](double x, int n) {
        return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(n)));
      };
      const int i0 = std::max(0, cell(std::ceil((p[ua] - rr - lo[ua]) / su - 0.5), nu));
      const int i1 = std::min(nu - 1, cell(std::floor((p[ua] + rr - lo[ua]) / su - 0.5), nu));
      const int j0 = std::max(0, cell(std::ceil((p[va] - rr - lo[va]) / sv - 0.5), nv));
      const int j1 = std::min(nv - 1, cell(std::floor((p[va] + rr - lo[va]) / sv - 0.5), nv));
      Eigen::Vector3d q;
      q[axis] = plane;
      for (int j = j0; j <= j1; ++j) {
        q[va] = lo[va] + (j + 0.5) * sv;
        const double dv = q[va] - p[va];
        for (int i = i0; i <= i1; ++i) {
          q[ua] = lo[ua] + (i + 0.5) * su;
          const double du = q[ua] - p[ua];
          if (du * du + dv * dv + d * d <= r2) out.push_back(q);
        }
      }
    }
  }
}

namespace {

// Within 15 m (horizontally) of some point of the path.
bool nearPath(const recordings::BuildingSpec& bl, const std::vector<Eigen::Vector3d>& path) {
  for (const auto& p : path) {
    const double dx = std::max(std::abs(p.x() - bl.center_W.x()) - 0.5 * bl.size_m.x(), 0.0);
    const double dy = std::max(std::abs(p.y() - bl.center_W.y()) - 0.5 * bl.size_m.y(), 0.0);
    if (dx * dx + dy * dy <= 15.0 * 15.0) return true;
  }
  return false;
}

std::vector<Eigen::Vector2d> box(double ax, double bx, double ay, double by) {
  return {{ax, ay}, {bx, ay}, {bx, by}, {ax, by}};
}

}  // namespace

std::vector<BuildingOutline> buildingOutlines(const std::vector<recordings::BuildingSpec>& buildings,
                                              bool side, const std::vector<Eigen::Vector3d>& path) {
  double top_max = 1.0;
  for (const auto& bl : buildings) top_max = std::max(top_max, bl.top_m);
  std::vector<BuildingOutline> out;
  for (const auto& bl : buildings) {
    const double ax = bl.center_W.x() - 0.5 * bl.size_m.x(), bx = bl.center_W.x() + 0.5 * bl.size_m.x();
    const double share = std::clamp(bl.top_m / top_max, 0.0, 1.0);
    if (side) {
      if (nearPath(bl, path)) out.push_back({box(ax, bx, bl.base_m, bl.top_m), true, share});
      continue;
    }
    if (bl.prism()) {
      out.push_back({bl.footprint_W, false, share});
      continue;
    }
    const double ay = bl.center_W.y() - 0.5 * bl.size_m.y(), by = bl.center_W.y() + 0.5 * bl.size_m.y();
    out.push_back({box(ax, bx, ay, by), true, share});
  }
  return out;
}

const char* buildingLegend(bool side) {
  return side ? "building within 15 m of path" : "building (darker: taller)";
}

}  // namespace pav::trainer

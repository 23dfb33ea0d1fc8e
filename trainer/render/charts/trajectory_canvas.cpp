#include "trainer/render/charts/trajectory_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "trainer/world/city.hpp"

namespace pav::trainer {

void addExtent(const recordings::ObstacleSpec& b, int axis, ValueRange& rx, ValueRange& ry) {
  rx.add(b.center_W.x() - 0.5 * b.size_m.x()), rx.add(b.center_W.x() + 0.5 * b.size_m.x());
  ry.add(b.center_W[axis] - 0.5 * b.size_m[axis]), ry.add(b.center_W[axis] + 0.5 * b.size_m[axis]);
}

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

void TrajectoryCanvas::put(int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= w || y >= h) return;
  std::copy(c.begin(), c.end(), rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(y) * w + x));
}

void TrajectoryCanvas::fill(double x0, double x1, double y0, double y1, const Rgb& c) {
  for (int y = py(std::max(y0, y1)); y <= py(std::min(y0, y1)); ++y)
    for (int x = px(std::min(x0, x1)); x <= px(std::max(x0, x1)); ++x) put(x, y, c);
}

void TrajectoryCanvas::fillObstacle(const recordings::ObstacleSpec& b, int axis, const Rgb& c) {
  fill(b.center_W.x() - 0.5 * b.size_m.x(), b.center_W.x() + 0.5 * b.size_m.x(),
       b.center_W[axis] - 0.5 * b.size_m[axis], b.center_W[axis] + 0.5 * b.size_m[axis], c);
}

void TrajectoryCanvas::fillPolygon(const std::vector<Eigen::Vector2d>& corners, const Rgb& c, double alpha,
                                   const Rgb& edge) {
  if (corners.size() < 3) return;
  std::vector<double> cx, cy;  // the corners in pixels
  for (const auto& q : corners) cx.push_back((q.x() - x_lo) * sx), cy.push_back((y_hi - q.y()) * sy);
  const std::size_t n = corners.size();
  const auto [lo, hi] = std::minmax_element(cy.begin(), cy.end());
  // Even-odd scan lines through pixel centres.
  for (int y = std::max(0, static_cast<int>(std::floor(*lo))); y <= std::min(h - 1, static_cast<int>(*hi));
       ++y) {
    const double yc = y + 0.5;
    std::vector<double> xs;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t j = (k + 1) % n;
      if ((cy[k] <= yc) != (cy[j] <= yc))
        xs.push_back(cx[k] + (yc - cy[k]) / (cy[j] - cy[k]) * (cx[j] - cx[k]));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      for (int x = std::max(0, static_cast<int>(std::lround(xs[k])));
           x < std::min(w, static_cast<int>(std::lround(xs[k + 1]))); ++x) {
        auto* p = &rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                            static_cast<std::size_t>(x))];
        for (int ch = 0; ch < 3; ++ch)
          p[ch] = static_cast<std::uint8_t>(std::lround((1.0 - alpha) * p[ch] + alpha * c[ch]));
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = (k + 1) % n;
    const int steps = std::max(1, static_cast<int>(std::hypot(cx[j] - cx[k], cy[j] - cy[k])));
    for (int s = 0; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      put(static_cast<int>(std::lround(cx[k] + f * (cx[j] - cx[k]))),
          static_cast<int>(std::lround(cy[k] + f * (cy[j] - cy[k]))), edge);
    }
  }
}

std::size_t TrajectoryCanvas::fillBuildings(const recordings::Scenario& scenario, bool side,
                                            const std::vector<Eigen::Vector3d>& path) {
  const auto outlines = buildingOutlines(cityBuildings(scenario.city), side, path);
  for (const auto& bl : outlines) {
    const auto grey = static_cast<std::uint8_t>(std::lround(215 - 120 * bl.height_share));
    if (side)
      fillPolygon(bl.corners, {136, 136, 136}, 0.35, {102, 102, 102});
    else
      fillPolygon(bl.corners, {grey, grey, grey}, 1.0, {102, 102, 102});
  }
  return outlines.size();
}

void TrajectoryCanvas::fillGround(const Rgb& c) {
  for (int y = py(0.0); y < h; ++y)
    for (int x = 0; x < w; ++x) put(x, y, c);
}

void TrajectoryCanvas::segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int axis, const Rgb& c) {
  const int steps = std::max(1, static_cast<int>(std::hypot((b.x() - a.x()) * sx, (b[axis] - a[axis]) * sy)));
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const int x = px(a.x() + f * (b.x() - a.x())), y = py(a[axis] + f * (b[axis] - a[axis]));
    put(x, y, c), put(x, y + 1, c), put(x + 1, y, c);
  }
}

}  // namespace pav::trainer

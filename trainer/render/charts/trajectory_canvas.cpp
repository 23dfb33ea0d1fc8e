#include "trainer/render/charts/trajectory_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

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

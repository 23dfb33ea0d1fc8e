// The drawing area of a trajectory figure (a session's, writeTrajectoryFigure; several sessions', the
// overlay's) and the pieces such figures share: extents, obstacle boxes, the ground, the path.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/render/charts/line_plot.hpp"

namespace pav::trainer {

/// Adds an obstacle's box to the extents of a trajectory figure: its x span to rx, its span along `axis`
/// (1: y, seen from above; 2: z, from the side) to ry.
void addExtent(const recordings::ObstacleSpec& box, int axis, ValueRange& rx, ValueRange& ry);

/// x across, y (from above) or z (from the side) up, in metres with equal scales, fitted to the extents
/// given (padded by 5 % of the x span, at least 2 m tall and a quarter as tall as wide), 800 px wide, an RGB8
/// image on a light background.
struct TrajectoryCanvas {
  using Rgb = std::array<std::uint8_t, 3>;
  /// Extents with lo > hi (nothing in them) become [0, 1].
  TrajectoryCanvas(double x_min, double x_max, double y_min, double y_max);
  int px(double x) const;
  int py(double y) const;
  /// One pixel, nothing outside the image.
  void put(int x, int y, const Rgb& c);
  /// A filled box between two corners (metres).
  void fill(double x0, double x1, double y0, double y1, const Rgb& c);
  /// An obstacle's box seen along the other axis (axis as in addExtent).
  void fillObstacle(const recordings::ObstacleSpec& box, int axis, const Rgb& c);
  /// A filled polygon (metres, x across and the view's vertical up), blended over what is there with opacity
  /// alpha, its edges 1 px in edge.
  void fillPolygon(const std::vector<Eigen::Vector2d>& corners, const Rgb& c, double alpha, const Rgb& edge);
  /// The scenario's city as trainer::buildingOutlines gives it for this view (side: the buildings near path),
  /// shaded as the report's map shades them. Returns the number drawn (0: no legend entry).
  std::size_t fillBuildings(const recordings::Scenario& scenario, bool side,
                            const std::vector<Eigen::Vector3d>& path);
  /// Everything below z = 0 (the ground, seen from the side).
  void fillGround(const Rgb& c);
  /// The path from a to b (x across, `axis` up), a pixel step at a time, 2 px thick.
  void segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int axis, const Rgb& c);
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0, sx = 1.0, sy = 1.0;
  int w = 800, h = 120;
  std::vector<std::uint8_t> rgb;
};

}  // namespace pav::trainer

// The city of a scenario, compiled: its explicit buildings and the blocks of its procedural grid as one list
// of boxes, and the lattice of points the "points" sensor sees on their faces near the vehicle.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "recordings/scenario/urban.hpp"

namespace pav::trainer {

/// Every building of the city: the explicit ones in their order, then the grid's blocks (x fastest), vacant
/// blocks skipped. The same spec gives the same city (the grid draws from its own seed, a pinned sampler).
std::vector<recordings::BuildingSpec> cityBuildings(const recordings::CitySpec& city);

/// A building as a map draws it (the report's SVG maps, the PNG trajectory figures of plot and fly): its
/// outline in the view's plane and its shade.
struct BuildingOutline {
  // From above: the footprint in x-y (a prism's polygon, else the rectangle's corners); from the side: the
  // x span from base to top in x-z.
  std::vector<Eigen::Vector2d> corners;
  bool rectangle = true;      // corners are the axis-aligned box corners[0] (low) .. corners[2] (high)
  double height_share = 0.0;  // top over the tallest top of the city (at least 1 m): darker is taller
};

/// The buildings a map of a path shows: from above every one; from the side only those within 15 m
/// (horizontally) of a point of the path, as the rest of the city would hide it.
std::vector<BuildingOutline> buildingOutlines(const std::vector<recordings::BuildingSpec>& buildings,
                                              bool side, const std::vector<Eigen::Vector3d>& path);

/// The legend's words for buildingOutlines' drawing.
const char* buildingLegend(bool side);

/// A height from the distribution, with u1, u2 uniform in [0, 1): uniform in [min, max], or lognormal
/// (median, sigma) clamped to [min, max].
double drawHeight(const recordings::HeightDistribution& h, double u1, double u2);

/// Appends to out the lattice points of a box's faces that face p_W (back faces are hidden) and lie within
/// range_m of it. Each face is divided into cells of at most spacing_m a side; a point sits at each cell's
/// centre, on the face, so the lattice is fixed in the world (static points stay static as the vehicle
/// moves). with_bottom: the bottom face too (a building standing on the ground has none to see).
void appendFacePoints(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W, double spacing_m,
                      bool with_bottom, const Eigen::Vector3d& p_W, double range_m,
                      std::vector<Eigen::Vector3d>& out);

}  // namespace pav::trainer

// Simple polygons in the x-y plane: the footprints of prism buildings and the outlines of geofences share
// these routines (validation, containment, distances, triangulation). Pure: no I/O.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace pav::recordings {

/// Twice the signed area (positive: counter-clockwise).
double signedArea2(const std::vector<Eigen::Vector2d>& polygon);

/// Empty when the polygon is simple (at least three finite vertices, non-zero area, no two edges meeting
/// except neighbours at their shared vertex, no repeated vertex), else what is wrong ("edges 0 and 2 cross").
std::string polygonProblem(const std::vector<Eigen::Vector2d>& polygon);

/// Whether p lies inside (crossing number; a point on the boundary may go either way).
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// Distance from p to the polygon's boundary (its edges).
double distanceToBoundary(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// Distance from p to the segment ab.
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b);

/// The polygon counter-clockwise (reversed if it was clockwise).
std::vector<Eigen::Vector2d> counterClockwise(std::vector<Eigen::Vector2d> polygon);

/// Triangles (vertex indices, counter-clockwise) covering a simple counter-clockwise polygon, by ear
/// clipping: n - 2 of them.
std::vector<std::array<int, 3>> triangulate(const std::vector<Eigen::Vector2d>& ccw_polygon);

/// Distance from p to the prism over a simple polygon from base to top (0 inside): exact.
double distanceToPrism(const std::vector<Eigen::Vector2d>& polygon, double base_m, double top_m,
                       const Eigen::Vector3d& p);

}  // namespace pav::recordings

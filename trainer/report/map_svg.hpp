// The report's maps: the trajectory from above (x-y) or from the side (x-z) over the city, airways, gates,
// geofences, obstacles, traffic routes and vertiports, at equal scales (a metre is a metre). Each layer is
// one <g data-series="..."> of the map's <svg>.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"

namespace pav::report {

/// A point of the drawn trajectory.
struct PathSample {
  double t_s;
  Eigen::Vector3d p_W;
};

/// What a map draws.
struct MapInput {
  const recordings::Scenario& scenario;
  const std::vector<PathSample>& path;           // in time order
  const std::vector<recordings::Event>& events;  // the impacts are marked
  std::string outcome;                           // in the title
};

/// The map as an <svg> element, kWidth px wide; side: x-z, else x-y.
std::string mapSvg(const MapInput& in, bool side);

}  // namespace pav::report

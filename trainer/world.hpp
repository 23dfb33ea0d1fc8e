// The world a scenario describes: obstacle geometry for ODE and the seeded
// points the "points" sensor reports.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "recordings/scenario.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {

struct World {
  std::vector<vehicle::Box> boxes;
  std::vector<Eigen::Vector3d> points_W;  // the "points" sensor's cloud, world frame
};

/// Builds the world; the same scenario (and seed) gives the same points.
World buildWorld(const recordings::Scenario& scenario);

/// Distance from p_W to the nearest box surface (0 inside); none without boxes.
std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W);

}  // namespace pav::trainer

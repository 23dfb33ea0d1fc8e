// A picture of what the scenario's left camera sees from a pose: the rendered grey image framed as a figure
// (title, view angles in degrees on the axes, a grey-level bar), for docs and for looking at a city.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// Renders the left camera of the scenario's rig on a vehicle at p_W, level, heading yaw (rad, ENU: 0 = +x),
/// at time t, and writes the framed figure as a PNG (atomically). Throws std::runtime_error naming the path.
void writeCameraView(const recordings::Scenario& scenario, const World& world, const Eigen::Vector3d& p_W,
                     double yaw_rad, double t_s, const std::string& title, const std::string& png_path);

}  // namespace pav::trainer

// The world -> render adapter: what a camera sees at time t, and the render options a scenario asks for.
#pragma once

#include <Eigen/Core>

#include "recordings/scenario/scenario.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// What a camera saw at time t: the world's boxes at their positions then.
RenderScene sceneAt(const recordings::Scenario& scenario, const World& world, double t_s);
/// The same without the static obstacles farther than radius_m from p_W, which a camera there cannot see when
/// radius_m holds its frustum (viewRadius): the same image, from boxes that no longer grow with the city.
RenderScene sceneAt(const recordings::Scenario& scenario, const World& world, double t_s,
                    const Eigen::Vector3d& p_W, double radius_m);
/// A radius about the body origin that holds both cameras' frusta out to the far plane.
double viewRadius(const recordings::SensorSpec& sensor);

/// Clip planes and texture of the scenario's camera and scene.
RenderOptions renderOptions(const recordings::Scenario& scenario);

}  // namespace pav::trainer

// The world -> render adapter: what a camera sees at time t, and the render options a scenario asks for.
#pragma once

#include "recordings/scenario.hpp"
#include "trainer/render/render.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// What a camera saw at time t: the world's boxes at their positions then.
RenderScene sceneAt(const recordings::Scenario& scenario, const World& world, double t_s);

/// Clip planes and texture of the scenario's camera and scene.
RenderOptions renderOptions(const recordings::Scenario& scenario);

}  // namespace pav::trainer

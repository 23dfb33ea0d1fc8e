// The parts of a session that its scenario implies, so every session of it (fly, replay, experiment, the
// safety suite, tests, benchmarks) records the same: the assist of assist.mode, the wind's frame fields and
// the airspace monitor. The runner asks for them here and knows none of them.
#pragma once

#include <memory>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/session/component.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

struct ScenarioComponents {
  std::unique_ptr<Assist> assist;
  // In the order they run, before the caller's components: the wind's fields (a plant with wind), then the
  // airspace monitor (an airspace or traffic).
  std::vector<std::unique_ptr<SessionComponent>> components;
};

/// The scenario's components over its world and plant, which must outlive them.
ScenarioComponents scenarioComponents(const recordings::Scenario& scenario, const World& world,
                                      const Plant& plant);

}  // namespace pav::trainer

// The assists a session can fly (assist.mode) as the runner's Assist stage (component.hpp): the paper's field
// and converter (eqs 13-14), the improved assist (avoidance/improved.hpp) or the safety filter
// (avoidance/filter.hpp), with what each records besides the runner's frame fields (docs/field.md).
#pragma once

#include <memory>

#include "avoidance/field.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/component.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// The scenario's assist; its state lives for the session. The world must outlive it (the filter's margin
/// reads the sampled obstacles' coverage).
std::unique_ptr<Assist> makeAssist(const recordings::Scenario& scenario, const World& world);

/// Eq 13 over a sensor reading (per-point velocities when it has them); a stale reading is no data: no force.
avoidance::CloudField fieldFromReading(const avoidance::FieldParams& field, const SensorReading& reading,
                                       const Eigen::Vector3d& v_WB_B);

}  // namespace pav::trainer

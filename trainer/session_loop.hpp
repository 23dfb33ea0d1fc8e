// The session loop: fixed physics step, control at its own rate, no clock.
#pragma once

#include <string>

#include "input/pilot.hpp"
#include "recordings/session.hpp"
#include "trainer/sensor.hpp"
#include "trainer/world.hpp"

namespace pav::trainer {

struct LoopOptions {
  bool record_frames = true;  // false: only events and summary (benchmarks)
};

/// Flies a scenario with the given pilot and sensor over the given world. Same inputs, same bytes.
recordings::Session runSession(const recordings::Scenario& scenario, const World& world, input::Pilot& pilot,
                               Sensor& sensor, const LoopOptions& options = {});

/// Flies a scenario headless with its scripted pilot and the "points" sensor.
recordings::Session runSession(const recordings::Scenario& scenario, const LoopOptions& options = {});

}  // namespace pav::trainer

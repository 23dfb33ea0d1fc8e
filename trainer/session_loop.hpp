// The session loop: fixed physics step, control at its own rate, no clock.
#pragma once

#include <string>

#include "recordings/session.hpp"

namespace pav::trainer {

struct LoopOptions {
  bool record_frames = true;  // false: only events and summary (benchmarks)
};

/// Flies a scenario headless with its scripted pilot. Same scenario, same bytes.
recordings::Session runSession(const recordings::Scenario& scenario, const LoopOptions& options = {});

}  // namespace pav::trainer

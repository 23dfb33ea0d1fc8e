// Human-factors metrics and the session summary, computed from frames and events alone (so a recovered
// journal gets the same summary as a live run): over a span of frames, by folding them into the
// frame-by-frame RunningSummary (running_summary.hpp), where the formulas are. Definitions: docs/metrics.md.
// Pure: no I/O.
#pragma once

#include <optional>
#include <span>

#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"

namespace pav::recordings {

struct MetricsOptions {
  double clearance_threshold_m = 1.0;  // "time below clearance" counts frames under this
  double reversal_threshold = 0.05;    // stick travel (full scale 1) that makes a direction change count
  double stopped_speed_mps = 0.1;      // at or under: the vehicle is stopped
  double force_epsilon = 1e-6;         // |F| under this is "no force" for sign reversals
  double bounce_hysteresis_m = 0.05;   // clearance must recover this much for a minimum to count as a bounce
  // An impact at or under this closing speed is a touch (outcome CONTACT), above it a CRASH: a multirotor's
  // landing gear is made for touchdowns at ArduPilot's default final descent speed, LAND_SPEED 0.5 m/s
  // (docs/metrics.md).
  double contact_max_speed_mps = 0.5;
};

/// The metrics of one session. Values that do not exist for a session (no obstacle, never stopped) are empty.
Metrics computeMetrics(const Scenario& scenario, std::span<const Frame> frames, std::span<const Event> events,
                       const MetricsOptions& options = {});

/// The summary: task outcome (stop, climb-over, collisions) and the metrics.
Summary summarize(const Scenario& scenario, std::span<const Frame> frames, std::span<const Event> events,
                  const std::string& status, const MetricsOptions& options = {});

}  // namespace pav::recordings

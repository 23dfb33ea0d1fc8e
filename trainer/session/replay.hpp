// Re-flying a recorded session: exact replay, and what-if re-flights.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "input/replay_pilot.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

struct ReplayResult {
  recordings::Session session;  // the re-flown session
  std::size_t frames_compared = 0;
  std::optional<std::size_t> first_divergence;  // frame index
  std::string divergence;  // "frame 12 (tick 60, t 0.06 s): key: recorded .., replayed .."
  bool aborted =
      false;  // the recorded session ended early (signal, crash + recover): re-flown to its end only
  double aborted_at_s = 0;  // t of its last recorded frame
};

/// An open-loop what-if that leaves the original flight by more than this is warned about: about three
/// vehicle diameters (arm radius 0.165 m), where the recorded stick starts to answer a situation the vehicle
/// is no longer in (docs/session-format.md).
inline constexpr double kOpenLoopDriftWarn_m = 1.0;

/// How far a re-flight got from the recorded flight: the largest distance between positions at the same tick.
struct Drift {
  double distance_m = 0.0;
  double t_s = 0.0;        // where it was largest
  std::size_t frames = 0;  // frames compared (the ticks both have)
};
Drift maxDrift(const recordings::Session& recorded, const recordings::Session& reflown);

/// A pilot that feeds back the recorded shaped commands of a session, tick by tick.
std::unique_ptr<input::ReplayPilot> replayPilotFor(const recordings::Session& recorded);

/// Re-simulates from the header (scenario, seed, sensor) and the recorded pilot inputs. With overrides
/// ("field.mu=30"), the scenario is changed first and no comparison is made. Throws ConfigError for a
/// session that cannot be replayed (unknown sensor, bad override). The pilot's assist toggles, resets,
/// flight-mode switches and end are re-applied from the recorded events. `extra` components run after the
/// replay's own (a video writer).
ReplayResult replaySession(const recordings::Session& recorded,
                           const std::vector<std::string>& overrides = {}, const WorldComponents& extra = {});

}  // namespace pav::trainer

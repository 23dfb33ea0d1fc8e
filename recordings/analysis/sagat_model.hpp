// The SAGAT answers a simulated participant gives (docs/studies.md, "The simulated participants' answers"):
// each query is known with a probability (a logistic of the participant's own skill, the assist's recent
// share of the command, the speed and the query), and answered from the truth with perception noise when
// known; when not, "don't know" or a guess. Seeded per participant and per session, cell and probe: the same
// inputs give the same answers, bit for bit. The effects are the model's assumptions, not findings: a study
// of simulated participants shows what the model puts in (docs/studies.md says so).
#pragma once

#include <cstdint>
#include <string>

#include "recordings/session/sagat.hpp"

namespace pav::recordings {

struct SagatModelInput {
  std::string participant;         // the participant's id: their skill (the same in all their sessions)
  std::uint64_t session_seed = 0;  // the session's draws (fly's participant seed)
  std::string condition, task;     // mixed into the session's draws: each cell its own
};

/// What the awareness depends on at the probe.
struct SagatSituation {
  SagatQuery query = SagatQuery::kObstacle;
  SagatTruth truth;
  int probe = 0;                     // the probe's index (its own draws)
  double recent_assist_share = 0.0;  // [0, 1]: the assist's share of the command over the last 5 s
  double speed_mps = 0.0;
};

/// The probability the participant knows the answer: logistic(1.2 + 0.6 skill - 2 share - 0.08 max(0, speed
/// - 5) + {obstacle 0, traffic -0.3, gate +0.3, altitude +0.5}), skill ~ N(0, 1) per participant.
double sagatAwareness(const SagatModelInput& in, const SagatSituation& s);

/// The answer: known, the truth with noise (distance x exp(N(0, 0.12)), bearing + N(0, 12 deg)) on the
/// window's ladder and clock ("none" when nothing is in range); not known, "don't know" half the time, else
/// a guess (a clock hour, a distance log-uniform in [2, 300] m, "none" one time in five where it can be).
SagatAnswer simulatedSagatAnswer(const SagatModelInput& in, const SagatSituation& s);

/// The ladder's step nearest to d (in ratio), and the clock hour nearest to b (degrees, in [0, 360)).
double nearestLadderStep(double d_m);
double nearestClockHour(double b_deg);

}  // namespace pav::recordings

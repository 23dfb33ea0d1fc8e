// The safety suite (`pavtrainer safety`, docs/safety.md): every encounter flown through the one runner under
// each condition (assist off, the paper's field, the improved assist, optionally each improved change alone),
// measured, and summarised per family and overall. Results are plain numbers that survive a text round trip
// bit for bit, so --jobs workers and the parent give the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input/human_operator.hpp"
#include "recordings/analysis/mcnemar.hpp"
#include "recordings/session/session.hpp"
#include "trainer/safety/encounters.hpp"

namespace pav::safety {

/// How an encounter is flown.
struct Condition {
  std::string name;  // "off", "paper", "improved", "improved:memory", ...
  bool assist = true;
  avoidance::AssistMode mode = avoidance::AssistMode::kPaper;
  avoidance::ImprovedParams improved;
  avoidance::FilterParams filter;  // mode kFilter
  // Flown by a simulated participant (the operator model, input/human_operator.hpp, around the careless
  // pilot) instead of the careless pilot alone: participant (encounter index mod their number), each seeded
  // from the encounter. Named "op:" + the condition.
  bool participants = false;
};

/// --mode paper | improved | filter | both (paper and improved) | all (the three): "off" and the mode(s)
/// named. ablation: also the improved mode with one change at a time (each alone on the paper's field).
/// pilot: careless (the default), participants (every condition flown by the simulated participants, named
/// "op:..."), both (the careless conditions, then the participants'). Throws std::invalid_argument for
/// another mode or pilot.
std::vector<Condition> conditions(const std::string& mode, bool ablation,
                                  const std::string& pilot = "careless");

/// The simulated participant who flies encounter `index` of a suite: participants[index mod size], its
/// remnant seeded from (the encounter's scenario seed, the participant's index). participants not empty.
input::OperatorParams participantFor(const Encounter& e,
                                     const std::vector<input::OperatorParams>& participants);

/// The scenario of an encounter under a condition, with the --set overrides applied (ConfigError for a bad
/// one).
recordings::Scenario scenarioFor(const Encounter& e, const Condition& c,
                                 const std::vector<std::string>& overrides);

/// Flies the scenario (scenarioFor) with the careless pilot and the points sensor through runSession;
/// participant not null: through that simulated participant (the operator model around the careless pilot,
/// recorded in the session's participant fields).
recordings::Session fly(const Encounter& e, const recordings::Scenario& scenario,
                        const input::OperatorParams* participant = nullptr);

/// What the suite keeps of one flight.
struct RunResult {
  std::size_t index = 0;      // encounter
  std::size_t condition = 0;  // index into the suite's conditions
  int family = 0;
  int collisions = 0;            // contact episodes with obstacles
  int ground_contacts = 0;       // with the ground
  double min_clearance_m = 0.0;  // hull to the nearest obstacle surface over the flight (NaN: none)
  double standoff_m = 0.0;       // median clearance while stopped in the SOI (NaN: never stopped)
  int reversals = 0;             // sign reversals of the capped force, x or y, beyond 5 % of F_max
  int reversals_any = 0;         // the same at any size (metrics' force_sign_reversals, |F| > 1e-6)
  int bounces = 0;               // local minima of clearance in the SOI beyond the first (metrics)
  // Minimal intervention: the assist's change to the pilot's command, each channel over the pilot's full
  // range (roll, pitch, thrust), as a Euclidean norm: its mean over the flight, and the share of control
  // ticks in which it is not zero.
  double change_mean = 0.0;
  double changed_share = 0.0;
  bool stuck = false;  // a window of 5 s, before the target, in which the vehicle got less than 0.5 m closer
  int breaches = 0;    // filter_breach events (outside the filter's assumptions)
  bool reached = false;    // the careless pilot's target (Task)
  double reach_s = 0.0;    // when (NaN: not reached)
  double nominal_s = 0.0;  // the straight path at speed
  double speed_mps = 0.0;
};

/// The flight's numbers.
RunResult measure(const Encounter& e, std::size_t condition, const recordings::Session& session);

/// One result as a line of text (no newline) and back, every double as %.17g: exact.
std::string resultLine(const RunResult& r);
RunResult parseResultLine(const std::string& line);

/// Runs encounters [first, first + count) under every condition, in index then condition order. record_dir
/// not empty: every flight's session is also written there as NAME-CONDITION + record_ext (".json", or
/// ".json.zst": zstd-compressed; replayable).
std::vector<RunResult> runRange(std::uint64_t seed, std::size_t first, std::size_t count,
                                const input::CarelessParams& careless, const std::vector<Condition>& conds,
                                const std::vector<std::string>& overrides, const std::string& record_dir = "",
                                const std::vector<input::OperatorParams>& participants = {},
                                const std::string& record_ext = ".json");

/// A 95 % Wilson score interval for k successes in n trials.
struct Interval {
  double lo = 0.0, hi = 0.0;
};
Interval wilson(std::size_t k, std::size_t n);

/// Per family (and "all") and condition.
struct Stats {
  std::string family;
  std::string condition;
  std::size_t n = 0;
  std::size_t collided = 0;  // encounters with at least one obstacle contact
  double collision_rate = 0.0;
  Interval collision_ci;
  double contacts_mean = 0.0;       // obstacle contact episodes per encounter
  double ground_mean = 0.0;         // ground contacts per encounter
  double clearance_median_m = 0.0;  // of the closest approaches
  double clearance_min_m = 0.0;     // the closest of all
  double standoff_median_m = 0.0;   // of the encounters that stopped (NaN: none did)
  double reversals_mean = 0.0;      // beyond 5 % of F_max
  double reversals_any_mean = 0.0;
  double bounces_mean = 0.0;
  double change_mean = 0.0;    // of the runs' mean |command change|
  double changed_share = 0.0;  // of the runs' share of ticks changed
  double stuck_rate = 0.0;
  double breaches_mean = 0.0;
  double reached_rate = 0.0;
  double time_ratio_median = 0.0;  // reach time over the straight path's, of those that reached (NaN: none)
};

/// Results sorted by (index, condition) summarised: the families in order, then "all", each for every
/// condition.
std::vector<Stats> summarise(const std::vector<RunResult>& results, const std::vector<Condition>& conds);

/// Two conditions' outcomes on the same encounters (one family, or "all"): how many collided under both,
/// under one only, under neither, and McNemar's exact p for "they collide equally often".
struct PairedCollisions {
  std::string family;
  std::string a, b;  // condition names, a before b in the suite's order
  recordings::PairedBinary counts;
  double p = 1.0;
};

/// Every pair of conditions (a before b in conds' order), per family in order and then "all". Encounters
/// flown under only one of the two do not count.
std::vector<PairedCollisions> pairedCollisions(const std::vector<RunResult>& results,
                                               const std::vector<Condition>& conds);

/// The paired table `pavtrainer safety` prints after the per-condition one: the "all" rows.
std::string pairedTableText(const std::vector<PairedCollisions>& paired);

/// The table `pavtrainer safety` prints.
std::string tableText(const std::vector<Stats>& stats, std::size_t count, std::uint64_t seed);
/// Every Stats row as CSV (header line first), and the whole report as JSON (stats, the paired collision
/// outcomes of every pair of conditions, and per-run results).
std::string csvText(const std::vector<Stats>& stats);
std::string jsonText(const std::vector<Stats>& stats, const std::vector<RunResult>& results,
                     const std::vector<Condition>& conds, std::size_t count, std::uint64_t seed);

}  // namespace pav::safety

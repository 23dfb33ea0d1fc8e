// SAGAT freeze probes (Endsley 1988), as a session defines, stores and scores them (docs/studies.md,
// "Awareness probes"; docs/session-format.md, "sagat"): at given or seeded random times the simulation
// freezes, the scene is hidden, and the pilot answers queries about the situation ("where is the nearest
// obstacle?"), each scored against the truth the session computed at that tick. Pure: no I/O, no JSON.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pav::recordings {

/// What a probe asks.
enum class SagatQuery {
  kObstacle,  // the nearest obstacle surface (a scenario obstacle or a building; not traffic): where and how
              // far
  kTraffic,   // the nearest traffic PAV (its centre): where and how far
  kGate,      // the next gate of the route (its centre): how far
  kAltitude,  // own height above the ground
};
inline constexpr std::size_t kSagatQueries = 4;
/// Their keys in files and options, in this order.
inline constexpr std::array<const char*, kSagatQueries> kSagatQueryKeys = {"obstacle", "traffic", "gate",
                                                                           "altitude"};
/// The question as the window asks it.
inline constexpr std::array<const char*, kSagatQueries> kSagatQuestions = {
    "Where is the nearest obstacle?", "Where is the nearest other aircraft?", "How far is the next gate?",
    "How high are you above the ground?"};
const char* sagatQueryKey(SagatQuery q);
/// The query of a key; none for another text.
std::optional<SagatQuery> sagatQueryOf(const std::string& key);
/// Whether the answer has a bearing (obstacle, traffic) besides the distance.
bool sagatHasBearing(SagatQuery q);
/// Whether "nothing within range" can be the truth (obstacle, traffic).
bool sagatMayBeNone(SagatQuery q);

/// How far a query looks: farther is "none within range".
inline constexpr double kSagatRange_m = 1000.0;
/// The scoring rules (docs/studies.md): a distance is right within 25 % of the truth or 2 m, whichever is
/// more; a bearing within 30 degrees (a clock hour either side). A bearing is not scored when the thing is
/// steeply above or below (its elevation over 60 degrees: "which way" has no answer there).
inline constexpr double kSagatDistanceTolerance = 0.25, kSagatDistanceFloor_m = 2.0;
inline constexpr double kSagatBearingTolerance_deg = 30.0, kSagatMaxElevation_deg = 60.0;

/// The distances the window offers, ascending from 1 m to kSagatRange_m, each at most 1.5 times the one
/// before: every truth in range has an answer that is right.
const std::vector<double>& sagatDistanceLadder();
/// The bearings the window offers: the twelve clock hours, 0 (12 o'clock, ahead), 30 (1 o'clock, right of
/// the nose), ... 330.
inline constexpr int kSagatClockStep_deg = 30;

/// What was true at the probe's tick.
struct SagatTruth {
  std::optional<double> distance_m;   // none: nothing within kSagatRange_m (obstacle, traffic), or no gate
  std::optional<double> bearing_deg;  // [0, 360) clockwise from the nose, seen from above; none: not scored
};

/// What the pilot answered.
struct SagatAnswer {
  enum class Kind {
    kUnknown,  // "don't know" (or the probe was skipped): scored wrong
    kNone,     // nothing within range
    kValue,    // distance_m (and bearing_deg when the query has one)
  };
  Kind kind = Kind::kUnknown;
  double distance_m = 0.0, bearing_deg = 0.0;
};

struct SagatItem {
  SagatQuery query = SagatQuery::kObstacle;
  SagatTruth truth;
  SagatAnswer answer;
};

/// One freeze: its tick and time, and each query's truth and answer.
struct SagatProbe {
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::vector<SagatItem> items;
};

/// A session's probes (the session's "sagat" block).
struct Sagat {
  std::string source = "window";  // "window" (a person answered) | "model" (a simulated participant)
  std::vector<SagatProbe> probes;
};

/// The signed difference a - b in degrees, wrapped into (-180, 180].
double bearingDifference_deg(double a_deg, double b_deg);
/// Whether the answer is right by the rules above (a "don't know" is wrong).
bool sagatCorrect(const SagatItem& item);
/// The share of items answered right, over every probe (only the query's items when given); none without
/// items.
std::optional<double> sagatScore(const Sagat& sagat, std::optional<SagatQuery> only = std::nullopt);

/// Empty when the block is valid, else its field ("probes[1].items[0].answer.distance_m"), value and rule:
/// probes in tick order at non-negative times, a known query, finite distances in [0, kSagatRange_m],
/// bearings in [0, 360), the source "window" or "model".
struct SagatProblem {
  std::string field, value, rule;
};
std::optional<SagatProblem> sagatProblem(const Sagat& sagat);
/// sagatProblem as a ConfigError naming file and where.field (where: "sagat").
void checkSagat(const Sagat& sagat, const std::string& file, const std::string& where);

/// When a session's probes come (fly --sagat, an experiment's or a lesson's "sagat" block).
struct SagatPlan {
  std::vector<double> times_s;  // given times (ascending)
  // Or `count` times drawn uniformly in [min_s, max_s] (seeded by the session's seed: every condition of a
  // participant and seed freezes at the same times), sorted.
  int random_count = 0;
  double random_min_s = 0.0, random_max_s = 0.0;
  std::vector<SagatQuery> queries;  // what each probe asks, in order; empty: every query the scenario has
  bool empty() const { return times_s.empty() && random_count == 0; }
};

/// fly's options as a plan: --sagat "T1,T2,..." or "random:COUNT:MIN:MAX", --sagat-queries "obstacle,gate"
/// (empty: every query that applies). Throws ConfigError naming the option and value.
SagatPlan parseSagatOptions(const std::string& sagat, const std::string& queries);
/// The plan as those two options (what a batch cell is given).
std::pair<std::string, std::string> sagatOptions(const SagatPlan& plan);
/// The plan's times for a session: the given ones, or the seeded draws. Deterministic.
std::vector<double> sagatTimes(const SagatPlan& plan, std::uint64_t seed);

}  // namespace pav::recordings

#include "recordings/session/sagat.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/random.hpp"
#include "core/text.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {
namespace {

using Q = SagatQuery;

// A whole text as a finite number, or none.
std::optional<double> number(const std::string& t) {
  if (t.empty() || std::isspace(static_cast<unsigned char>(t[0]))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (errno != 0 || end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

constexpr const char* kOption = "(command line)";

std::vector<double> parseTimes(const std::string& text) {
  std::vector<double> times;
  for (const auto& part : core::splitAt(text, ',')) {
    const auto v = number(part);
    if (!v || *v < 0)
      throw ConfigError(kOption, "--sagat", text,
                        "each probe time must be a number of seconds >= 0 (\"T1,T2,...\" or "
                        "\"random:COUNT:MIN:MAX\"); \"" +
                            part + "\" is not");
    if (!times.empty() && *v <= times.back())
      throw ConfigError(kOption, "--sagat", text, "the probe times must be strictly ascending");
    times.push_back(*v);
  }
  return times;
}

void parseRandom(const std::string& text, SagatPlan& plan) {
  const auto parts = core::splitAt(text.substr(7), ':');
  const auto bad = [&](const std::string& rule) { throw ConfigError(kOption, "--sagat", text, rule); };
  if (parts.size() != 3) bad("must be random:COUNT:MIN:MAX (COUNT probes drawn in [MIN, MAX] s)");
  const auto count = number(parts[0]), lo = number(parts[1]), hi = number(parts[2]);
  if (!count || *count < 1 || *count > 100 || std::floor(*count) != *count)
    bad("COUNT must be a whole number in [1, 100]");
  if (!lo || !hi || *lo < 0 || *hi < *lo) bad("MIN and MAX must be seconds with 0 <= MIN <= MAX");
  plan.random_count = static_cast<int>(*count);
  plan.random_min_s = *lo;
  plan.random_max_s = *hi;
}

}  // namespace

const char* sagatQueryKey(SagatQuery q) {
  return kSagatQueryKeys[static_cast<std::size_t>(q)];
}

std::optional<SagatQuery> sagatQueryOf(const std::string& key) {
  for (std::size_t i = 0; i < kSagatQueries; ++i)
    if (key == kSagatQueryKeys[i]) return static_cast<SagatQuery>(i);
  return std::nullopt;
}

bool sagatHasBearing(SagatQuery q) {
  return q == Q::kObstacle || q == Q::kTraffic;
}

bool sagatMayBeNone(SagatQuery q) {
  return q == Q::kObstacle || q == Q::kTraffic;
}

const std::vector<double>& sagatDistanceLadder() {
  static const std::vector<double> ladder = {1,  1.5, 2,  3,   4,   5,   7,   10,  15,  20,  30,
                                             40, 50,  70, 100, 150, 200, 300, 400, 500, 700, 1000};
  return ladder;
}

double bearingDifference_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

bool sagatCorrect(const SagatItem& it) {
  const auto& t = it.truth;
  const auto& a = it.answer;
  if (a.kind == SagatAnswer::Kind::kUnknown) return false;
  if (!t.distance_m) return a.kind == SagatAnswer::Kind::kNone;
  if (a.kind != SagatAnswer::Kind::kValue) return false;
  const double tolerance = std::max(kSagatDistanceTolerance * *t.distance_m, kSagatDistanceFloor_m);
  if (std::abs(a.distance_m - *t.distance_m) > tolerance) return false;
  if (!sagatHasBearing(it.query) || !t.bearing_deg) return true;
  return std::abs(bearingDifference_deg(a.bearing_deg, *t.bearing_deg)) <= kSagatBearingTolerance_deg;
}

std::optional<double> sagatScore(const Sagat& s, std::optional<SagatQuery> only) {
  std::size_t asked = 0, right = 0;
  for (const auto& p : s.probes) {
    for (const auto& it : p.items) {
      if (only && it.query != *only) continue;
      ++asked;
      right += sagatCorrect(it) ? 1 : 0;
    }
  }
  if (asked == 0) return std::nullopt;
  return static_cast<double>(right) / static_cast<double>(asked);
}

std::optional<SagatProblem> sagatProblem(const Sagat& s) {
  if (s.source != "window" && s.source != "model")
    return SagatProblem{"source", s.source, "must be \"window\" or \"model\""};
  const auto distance_ok = [](double d) { return std::isfinite(d) && d >= 0 && d <= kSagatRange_m; };
  const auto bearing_ok = [](double b) { return std::isfinite(b) && b >= 0 && b < 360; };
  for (std::size_t i = 0; i < s.probes.size(); ++i) {
    const auto& p = s.probes[i];
    const std::string at = "probes[" + std::to_string(i) + "]";
    if (!std::isfinite(p.t_s) || p.t_s < 0 || p.tick < 0)
      return SagatProblem{at + ".t", core::exactText(p.t_s), "must be a time >= 0 s at a tick >= 0"};
    if (i > 0 && p.tick < s.probes[i - 1].tick)
      return SagatProblem{at + ".tick", std::to_string(p.tick), "must not come before the probe before it"};
    for (std::size_t k = 0; k < p.items.size(); ++k) {
      const auto& it = p.items[k];
      const std::string item = at + ".items[" + std::to_string(k) + "]";
      if (static_cast<std::size_t>(it.query) >= kSagatQueries)
        return SagatProblem{item + ".query", std::to_string(static_cast<int>(it.query)), "is not a query"};
      if (it.truth.distance_m && !distance_ok(*it.truth.distance_m))
        return SagatProblem{item + ".truth.distance_m", core::exactText(*it.truth.distance_m),
                            "must be in [0, 1000] m"};
      if (it.truth.bearing_deg && !bearing_ok(*it.truth.bearing_deg))
        return SagatProblem{item + ".truth.bearing_deg", core::exactText(*it.truth.bearing_deg),
                            "must be in [0, 360)"};
      if (it.answer.kind == SagatAnswer::Kind::kNone && !sagatMayBeNone(it.query))
        return SagatProblem{item + ".answer", "none",
                            std::string("cannot be \"none\" for ") + sagatQueryKey(it.query)};
      if (it.answer.kind != SagatAnswer::Kind::kValue) continue;
      if (!distance_ok(it.answer.distance_m))
        return SagatProblem{item + ".answer.distance_m", core::exactText(it.answer.distance_m),
                            "must be in [0, 1000] m"};
      if (!bearing_ok(it.answer.bearing_deg))
        return SagatProblem{item + ".answer.bearing_deg", core::exactText(it.answer.bearing_deg),
                            "must be in [0, 360)"};
    }
  }
  return std::nullopt;
}

void checkSagat(const Sagat& s, const std::string& file, const std::string& where) {
  if (const auto p = sagatProblem(s)) throw ConfigError(file, where + "." + p->field, p->value, p->rule);
}

SagatPlan parseSagatOptions(const std::string& sagat, const std::string& queries) {
  SagatPlan plan;
  if (!sagat.empty()) {
    if (sagat.rfind("random:", 0) == 0) {
      parseRandom(sagat, plan);
    } else {
      plan.times_s = parseTimes(sagat);
    }
  }
  if (queries.empty()) return plan;
  if (sagat.empty())
    throw ConfigError(kOption, "--sagat-queries", queries, "needs --sagat (when the probes come)");
  for (const auto& key : core::splitAt(queries, ',')) {
    const auto q = sagatQueryOf(key);
    if (!q)
      throw ConfigError(kOption, "--sagat-queries", queries,
                        "\"" + key + "\" is not a query: obstacle, traffic, gate or altitude");
    if (std::find(plan.queries.begin(), plan.queries.end(), *q) != plan.queries.end())
      throw ConfigError(kOption, "--sagat-queries", queries, "\"" + key + "\" is listed twice");
    plan.queries.push_back(*q);
  }
  return plan;
}

std::pair<std::string, std::string> sagatOptions(const SagatPlan& plan) {
  std::string when, what;
  if (plan.random_count > 0) {
    when = "random:" + std::to_string(plan.random_count) + ":" + core::exactText(plan.random_min_s) + ":" +
           core::exactText(plan.random_max_s);
  } else {
    for (const double t : plan.times_s) when += (when.empty() ? "" : ",") + core::exactText(t);
  }
  for (const auto q : plan.queries) what += (what.empty() ? "" : ",") + std::string(sagatQueryKey(q));
  return {when, what};
}

std::vector<double> sagatTimes(const SagatPlan& plan, std::uint64_t seed) {
  if (plan.random_count <= 0) return plan.times_s;
  // A stream of its own (not the world's, the sensor's or the pilot's): the times change nothing else.
  core::Rng rng(core::mixSeed(seed, 0x5a6a7ull));
  std::vector<double> times;
  for (int i = 0; i < plan.random_count; ++i)
    times.push_back(rng.uniform(plan.random_min_s, plan.random_max_s));
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace pav::recordings

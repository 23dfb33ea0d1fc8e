#include "recordings/analysis/sagat_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"
#include "recordings/json/study_file.hpp"

namespace pav::recordings {
namespace {

constexpr double kQueryOffset[kSagatQueries] = {0.0, -0.3, 0.3, 0.5};  // obstacle, traffic, gate, altitude
constexpr double kDistanceNoise = 0.12, kBearingNoise_deg = 12.0;

double skill(const std::string& participant) {
  core::Rng person(fnv1a64("sagat-participant|" + participant));
  return person.normal();
}

core::Rng sessionStream(const SagatModelInput& in, const SagatSituation& s) {
  return core::Rng(fnv1a64("sagat-session|" + in.participant + "|" + std::to_string(in.session_seed) + "|" +
                           in.condition + "|" + in.task + "|" + std::to_string(s.probe) + "|" +
                           sagatQueryKey(s.query)));
}

double unit(double v) {
  return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
}

}  // namespace

double nearestLadderStep(double d) {
  const auto& ladder = sagatDistanceLadder();
  if (!(d > 0)) return ladder.front();
  double best = ladder.front();
  for (const double step : ladder)
    if (std::abs(std::log(step / d)) < std::abs(std::log(best / d))) best = step;
  return best;
}

double nearestClockHour(double b) {
  const double hour = std::round(b / kSagatClockStep_deg) * kSagatClockStep_deg;
  const double wrapped = std::fmod(hour, 360.0);
  return wrapped < 0 ? wrapped + 360.0 : wrapped;
}

double sagatAwareness(const SagatModelInput& in, const SagatSituation& s) {
  const double speed = std::isfinite(s.speed_mps) ? s.speed_mps : 0.0;
  const double logit = 1.2 + 0.6 * skill(in.participant) - 2.0 * unit(s.recent_assist_share) -
                       0.08 * std::max(0.0, speed - 5.0) + kQueryOffset[static_cast<std::size_t>(s.query)];
  return 1.0 / (1.0 + std::exp(-logit));
}

SagatAnswer simulatedSagatAnswer(const SagatModelInput& in, const SagatSituation& s) {
  core::Rng rng = sessionStream(in, s);
  // Every draw is made, known or not, so one answer's path does not shift another's.
  const double u_known = rng.uniform(), u_dont = rng.uniform(), u_none = rng.uniform();
  const double n_distance = rng.normal(), n_bearing = rng.normal();
  const double guess_hour = std::floor(rng.uniform(0.0, 12.0)) * kSagatClockStep_deg;
  const double guess_distance = std::exp(rng.uniform(std::log(2.0), std::log(300.0)));
  SagatAnswer a;
  if (u_known < sagatAwareness(in, s)) {
    if (!s.truth.distance_m) {
      a.kind = sagatMayBeNone(s.query) ? SagatAnswer::Kind::kNone : SagatAnswer::Kind::kUnknown;
      return a;
    }
    a.kind = SagatAnswer::Kind::kValue;
    a.distance_m = nearestLadderStep(*s.truth.distance_m * std::exp(kDistanceNoise * n_distance));
    a.bearing_deg =
        sagatHasBearing(s.query)
            ? nearestClockHour(s.truth.bearing_deg.value_or(guess_hour) + kBearingNoise_deg * n_bearing)
            : 0.0;
    return a;
  }
  if (u_dont < 0.5) return a;  // "don't know"
  if (sagatMayBeNone(s.query) && u_none < 0.2) {
    a.kind = SagatAnswer::Kind::kNone;
    return a;
  }
  a.kind = SagatAnswer::Kind::kValue;
  a.distance_m = nearestLadderStep(guess_distance);
  a.bearing_deg = sagatHasBearing(s.query) ? guess_hour : 0.0;
  return a;
}

}  // namespace pav::recordings

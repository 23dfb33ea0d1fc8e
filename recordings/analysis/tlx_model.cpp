#include "recordings/analysis/tlx_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/random.hpp"
#include "recordings/json/study_file.hpp"

namespace pav::recordings {
namespace {

double unit(double v) {
  return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
}

constexpr double kBiasSd = 8.0, kNoiseSd = 4.0, kImportanceSd = 10.0;

}  // namespace

TlxDrivers tlxDrivers(const Summary& s) {
  const double d = std::max(1.0, s.duration_s);
  const Metrics& m = s.metrics;
  TlxDrivers x;
  x.assist = unit(m.assist_share);
  x.near = unit(m.time_below_clearance_s / d);
  x.field = unit(s.debrief.time_in_field_s / d);
  x.stick = unit(0.5 * (m.stick_rms_roll + m.stick_rms_pitch));
  x.reversals = unit(m.stick_reversal_rate_hz / 2.0);
  x.collisions = unit((m.collisions + s.ground_contacts) / 3.0);
  x.disagreement = unit(m.disagreement.value_or(0.0));
  return x;
}

TlxRatings tlxBaseRatings(const TlxDrivers& x) {
  const auto r = [](double v) { return static_cast<int>(std::lround(v)); };
  return {
      r(20 + 50 * x.assist + 30 * x.near + 10 * x.field),             // mental
      r(10 + 60 * x.stick + 10 * x.reversals),                        // physical
      r(15 + 30 * x.near + 20 * x.reversals + 10 * x.field),          // temporal
      r(10 + 60 * x.collisions + 20 * x.near),                        // performance (high = failure)
      r(15 + 50 * x.stick + 20 * x.reversals + 10 * x.assist),        // effort
      r(10 + 40 * x.collisions + 25 * x.disagreement + 15 * x.near),  // frustration
  };
}

Tlx simulatedTlx(const Summary& summary, const TlxModelInput& in) {
  const TlxRatings base = tlxBaseRatings(tlxDrivers(summary));
  core::Rng person(fnv1a64("tlx-participant|" + in.participant));
  core::Rng session(fnv1a64("tlx-session|" + in.participant + "|" + std::to_string(in.session_seed) + "|" +
                            in.condition + "|" + in.task));
  std::array<double, kTlxScales> bias{}, importance{};
  for (auto& b : bias) b = kBiasSd * person.normal();
  for (auto& p : importance) p = kImportanceSd * person.normal();
  Tlx t;
  t.source = "model";
  for (std::size_t i = 0; i < kTlxScales; ++i) {
    const double v = base[i] + bias[i] + kNoiseSd * session.normal();
    t.ratings[i] = std::clamp(kTlxStep * static_cast<int>(std::lround(v / kTlxStep)), 0, 100);
  }
  if (in.weighted) {
    std::array<int, kTlxPairs> picks{};
    for (std::size_t k = 0; k < kTlxPairs; ++k) {
      const auto [a, b] = tlxPairs()[k];
      const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
      picks[k] = t.ratings[ub] + importance[ub] > t.ratings[ua] + importance[ua] ? b : a;
    }
    t.weights = tlxWeights(picks);
  }
  return t;
}

}  // namespace pav::recordings

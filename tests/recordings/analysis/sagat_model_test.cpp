// The simulated participant's SAGAT answers: bit for bit the same for the same inputs, each cell and probe
// its own draw, and the documented model's rates recovered by counting many draws (the logistic awareness and
// its effects, known answers scored right, the share of "don't know").
#include "recordings/analysis/sagat_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

using namespace pav::recordings;
using K = SagatAnswer::Kind;

namespace {

SagatSituation at(SagatQuery q, double d, double b, double share, int probe = 0) {
  SagatSituation s;
  s.query = q;
  s.truth.distance_m = d;
  s.truth.bearing_deg = b;
  s.recent_assist_share = share;
  s.probe = probe;
  return s;
}

bool same(const SagatAnswer& a, const SagatAnswer& b) {
  return a.kind == b.kind && a.distance_m == b.distance_m && a.bearing_deg == b.bearing_deg;
}

}  // namespace

TEST_CASE("SAGAT model: the same inputs the same answer, another cell or probe another draw", "[unit]") {
  const SagatModelInput in{"typical", 7, "paper", "study-dense-traffic"};
  const auto s = at(SagatQuery::kObstacle, 14.0, 80.0, 0.3);
  CHECK(same(simulatedSagatAnswer(in, s), simulatedSagatAnswer(in, s)));
  int differ = 0;
  for (int probe = 0; probe < 40; ++probe) {
    auto other = in;
    other.condition = "improved";
    differ += same(simulatedSagatAnswer(in, at(SagatQuery::kObstacle, 14.0, 80.0, 0.3, probe)),
                   simulatedSagatAnswer(other, at(SagatQuery::kObstacle, 14.0, 80.0, 0.3, probe)))
                  ? 0
                  : 1;
  }
  CHECK(differ > 5);
  CHECK(nearestLadderStep(14.0) == 15.0);
  CHECK(nearestLadderStep(0.2) == 1.0);
  CHECK(nearestClockHour(346.0) == 0.0);
  CHECK(nearestClockHour(44.0) == 30.0);
}

TEST_CASE("SAGAT model: awareness falls with the assist's share and speed, as its formula says", "[unit]") {
  const SagatModelInput in{"p1", 1, "c", "t"};
  const double base = sagatAwareness(in, at(SagatQuery::kObstacle, 10, 0, 0.0));
  CHECK(sagatAwareness(in, at(SagatQuery::kObstacle, 10, 0, 0.5)) < base);
  auto fast = at(SagatQuery::kObstacle, 10, 0, 0.0);
  fast.speed_mps = 15;
  CHECK(sagatAwareness(in, fast) < base);
  CHECK(sagatAwareness(in, at(SagatQuery::kAltitude, 10, 0, 0.0)) > base);
  // The logit moves by exactly -2 x share.
  const auto logit = [](double p) { return std::log(p / (1 - p)); };
  CHECK(logit(sagatAwareness(in, at(SagatQuery::kObstacle, 10, 0, 0.5))) == Approx(logit(base) - 1.0));
}

TEST_CASE("SAGAT model: counted over many sessions, the rates its documentation gives", "[unit]") {
  // With the participant's awareness p, a known answer is right unless the noise carries it past the
  // tolerance; not known, half are "don't know". Counting 4000 sessions recovers p (within 4 sigma).
  for (const double share : {0.0, 0.6}) {
    const SagatModelInput person{"counted", 0, "c", "t"};
    const double p = sagatAwareness(person, at(SagatQuery::kGate, 40, 0, share));
    int dont_know = 0, right = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      SagatModelInput in = person;
      in.session_seed = static_cast<std::uint64_t>(i);
      SagatItem it;
      it.query = SagatQuery::kGate;
      it.truth.distance_m = 40;
      it.answer = simulatedSagatAnswer(in, at(SagatQuery::kGate, 40, 0, share));
      dont_know += it.answer.kind == K::kUnknown ? 1 : 0;
      right += sagatCorrect(it) ? 1 : 0;
    }
    const double expected_dont = 0.5 * (1 - p), sd = std::sqrt(expected_dont * (1 - expected_dont) / n);
    INFO("share " << share << " awareness " << p);
    CHECK(std::abs(static_cast<double>(dont_know) / n - expected_dont) < 4 * sd);
    // Known answers: 40 m x exp(N(0, 0.12)) on the ladder is within 25 % nearly always; guesses rarely are.
    CHECK(static_cast<double>(right) / n > 0.85 * p);
    CHECK(static_cast<double>(right) / n < p + 0.5 * (1 - p) * 0.3);
  }
}

// The simulated participants' NASA-TLX (docs/studies.md): the documented formula, the ticks, the seeds.
#include "recordings/analysis/tlx_model.hpp"

#include <catch2/catch.hpp>

using namespace pav::recordings;

TEST_CASE("the TLX model: the documented base ratings, on the scale's ticks, the same for the same seeds",
          "[unit]") {
  // The formula of docs/studies.md at two corners: nothing happened, and everything at full scale.
  CHECK(tlxBaseRatings({}) == TlxRatings{20, 10, 15, 10, 15, 10});
  CHECK(tlxBaseRatings({1, 1, 1, 1, 1, 1, 1}) == TlxRatings{110, 80, 75, 90, 95, 90});
  Summary s;
  s.duration_s = 20;
  s.metrics.assist_share = 0.4;
  s.metrics.time_below_clearance_s = 5;  // a quarter of the flight
  s.metrics.stick_rms_roll = 0.3;
  s.metrics.stick_rms_pitch = 0.5;
  s.metrics.stick_reversal_rate_hz = 1.0;
  s.debrief.time_in_field_s = 10;
  const auto d = tlxDrivers(s);
  CHECK(d.assist == Approx(0.4));
  CHECK(d.near == Approx(0.25));
  CHECK(d.field == Approx(0.5));
  CHECK(d.stick == Approx(0.4));
  CHECK(d.reversals == Approx(0.5));
  const TlxModelInput in{"P01", 42, "assist-on", "paper-headon", true};
  const Tlx a = simulatedTlx(s, in), b = simulatedTlx(s, in);
  CHECK(a.ratings == b.ratings);
  CHECK(a.weights == b.weights);
  CHECK(a.source == "model");
  CHECK_FALSE(tlxProblem(a));  // on the ticks, in range, weights summing to 15
  // Another participant: another bias.
  Summary quiet;
  quiet.duration_s = 20;
  const Tlx other = simulatedTlx(quiet, {"P02", 0, "c", "t", false});
  CHECK(other.ratings != simulatedTlx(quiet, {"P01", 0, "c", "t", false}).ratings);
  // More assist and more time near obstacles: more mental demand, on average over participants.
  double low = 0, high = 0;
  Summary busy = quiet;
  busy.metrics.assist_share = 0.8;
  busy.metrics.time_below_clearance_s = 10;
  for (int p = 0; p < 50; ++p) {
    std::string id(1, 'P');
    id.append(std::to_string(p));
    low += simulatedTlx(quiet, {id, 1, "c", "t", false}).ratings[0];
    high += simulatedTlx(busy, {id, 1, "c", "t", false}).ratings[0];
  }
  CHECK((high - low) / 50 == Approx(50 * 0.8 + 30 * 0.5).margin(5));
}

// Each metric on a hand-built trace whose answer is known.
#include "recordings/analysis/metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using pav::recordings::Event;
using pav::recordings::Frame;
using pav::recordings::Scenario;

namespace {

constexpr double kDt = 0.01;

Scenario cubeAt10() {
  Scenario s;
  s.obstacles.push_back({});  // default: a 2 m cube centred at (10, 0, 1)
  return s;
}

std::vector<Frame> frames(std::size_t n) {
  std::vector<Frame> f(n);
  for (std::size_t i = 0; i < n; ++i) {
    f[i].tick = static_cast<std::int64_t>(i) * 10;
    f[i].t_s = static_cast<double>(i) * kDt;
  }
  return f;
}

}  // namespace

TEST_CASE("separation, time to collision and time below clearance", "[unit]") {
  // Clearance closes at 1 m/s from 5 m to 0.5 m, then holds.
  auto f = frames(601);
  for (auto& x : f) x.clearance_m = std::max(5.0 - x.t_s, 0.5);
  const auto m = computeMetrics(cubeAt10(), f, {});
  CHECK(*m.min_separation_m == Approx(0.5));
  CHECK(*m.min_ttc_s == Approx(0.5).margin(0.011));  // clearance / closing speed at the last closing frame
  // Below 1 m from t = 4 s (clearance 1) to the end at 6 s, frame-weighted
  CHECK(m.time_below_clearance_s == Approx(2.0).margin(0.02));
}

TEST_CASE("stick RMS and reversal rate of a sinusoid", "[unit]") {
  // roll = 0.5 sin(2 pi 1 Hz t) for 10 s: RMS 0.5/sqrt(2); 2 reversals a second; pitch still.
  auto f = frames(1001);
  for (auto& x : f) x.pilot_raw[0] = 0.5 * std::sin(2.0 * M_PI * x.t_s);
  const auto m = computeMetrics(cubeAt10(), f, {});
  CHECK(m.stick_rms_roll == Approx(0.5 / std::sqrt(2.0)).epsilon(0.01));
  CHECK(m.stick_rms_pitch == 0.0);
  CHECK(m.stick_reversal_rate_hz == Approx(2.0).epsilon(0.06));  // 19 or 20 of them in 10 s
  SECTION("tremor under the threshold is no reversal") {
    for (auto& x : f) x.pilot_raw[0] = 0.01 * std::sin(2.0 * M_PI * 5.0 * x.t_s);
    CHECK(computeMetrics(cubeAt10(), f, {}).stick_reversal_rate_hz == 0.0);
  }
}

TEST_CASE("assist share and disagreement", "[unit]") {
  auto f = frames(100);
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i].pilot.pitch_rad = 0.3;
    // the second half: the assist pulls back by 0.1 (opposed); the first half: nothing
    if (i >= 50) f[i].avoidance.pitch_rad = -0.1;
  }
  const auto m = computeMetrics(cubeAt10(), f, {});
  // |assist| / (|pilot| + |assist|) = 50 * 0.1 / (100 * 0.3 + 50 * 0.1)
  CHECK(m.assist_share == Approx(5.0 / 35.0).epsilon(0.02));
  CHECK(m.disagreement == 1.0);
  for (auto& x : f) x.avoidance.pitch_rad = x.avoidance.pitch_rad != 0.0 ? 0.1 : 0.0;  // agreeing
  CHECK(computeMetrics(cubeAt10(), f, {}).disagreement == 0.0);  // never opposes: defined, 0
  for (auto& x : f) x.avoidance.pitch_rad = 0.0;                 // the assist never acts (off, or no SOI)
  CHECK_FALSE(computeMetrics(cubeAt10(), f, {}).disagreement.has_value());
}

TEST_CASE("metrics a crash or a flight without approach leaves undefined are null, not 0", "[unit]") {
  // Closing at 1 m/s onto a surface at t = 2 s, then held against it (clearance 0, in contact), still.
  auto f = frames(400);
  for (auto& x : f) {
    x.n_in_soi = 10;
    x.clearance_m = std::max(2.0 - x.t_s, 0.0);
    x.in_contact = x.t_s > 2.0;
    x.v_WB_W.x() = x.in_contact ? 0.0 : 1.0;
  }
  const std::vector<Event> hit = {{2000, 2.0, "collision", "obstacle 1"}};
  auto m = computeMetrics(cubeAt10(), f, hit);
  CHECK_FALSE(m.standoff_m.has_value());  // stopped by the wall, not a stand-off
  REQUIRE(m.min_ttc_s);                   // the approach had times to collision; contact frames add no 0
  CHECK(*m.min_ttc_s > 0.0);
  CHECK(*m.min_ttc_s == Approx(0.01).margin(0.011));
  // Holding at 3 m, never approaching: no time to collision at all.
  for (auto& x : f) x.clearance_m = 3.0, x.in_contact = false;
  m = computeMetrics(cubeAt10(), f, {});
  CHECK_FALSE(m.min_ttc_s.has_value());
  REQUIRE(m.standoff_m);
  CHECK(*m.standoff_m == 3.0);
}

TEST_CASE("outcome: SAFE without contact, CONTACT at touch speeds, CRASH above 0.5 m/s or unknown",
          "[unit]") {
  auto f = frames(10);
  using pav::recordings::Impact;
  const auto impact = [](double v) {
    Impact i;
    i.obstacle_id = 1;
    i.speed_mps = v;
    return i;
  };
  CHECK(summarize(cubeAt10(), f, {}, "completed").outcome == std::string("SAFE"));
  std::vector<Event> events = {{10, 0.01, "collision", "", impact(0.3)},
                               {50, 0.05, "ground_contact", "", impact(0.5)}};
  auto s = summarize(cubeAt10(), f, events, "completed");
  CHECK(s.outcome == std::string("CONTACT"));  // 0.5 m/s itself is still a touch
  CHECK(*s.max_impact_speed_mps == 0.5);
  events.push_back({60, 0.06, "collision", "", impact(0.51)});
  CHECK(summarize(cubeAt10(), f, events, "completed").outcome == std::string("CRASH"));
  // A session recorded before impacts had a speed: assume the worst.
  const std::vector<Event> legacy = {{10, 0.01, "collision", "obstacle 1 at 0.1 m/s"}};
  s = summarize(cubeAt10(), f, legacy, "completed");
  CHECK(s.outcome == std::string("CRASH"));
  CHECK_FALSE(s.max_impact_speed_mps.has_value());
  f.back().in_contact = true;
  CHECK(summarize(cubeAt10(), f, {}, "completed").in_contact_at_end);
}

TEST_CASE("force sign reversals and bounces", "[unit]") {
  // F_x: -1 for 10 frames, 0 for 5 (ignored), +1, -1: two reversals. Clearance inside the SOI swings
  // between 2 and 1 m with a period of 20 frames.
  auto f = frames(70);
  const double fx[] = {-1, 0, 1, -1};
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i].F_rep_B.x() = i < 10 ? fx[0] : (i < 15 ? fx[1] : (i < 40 ? fx[2] : fx[3]));
    f[i].n_in_soi = 5;
    f[i].clearance_m = 1.5 + 0.5 * std::cos(2.0 * M_PI * static_cast<double>(i) / 20.0);
  }
  const auto m = computeMetrics(cubeAt10(), f, {});
  CHECK(m.force_sign_reversals == 2);
  // Minima at i = 10, 30 and 50 are each confirmed by a recovery; the fall toward i = 70 is not. The first
  // approach is no bounce: 3 - 1.
  CHECK(m.bounces == 2);
}

TEST_CASE("stand-off, completion time and collisions", "[unit]") {
  auto f = frames(300);
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i].n_in_soi = i < 200 ? 10 : 0;
    f[i].clearance_m = 1.4;
    f[i].v_WB_W.x() = i < 100 ? 1.0 : 0.02;  // stopped from frame 100
    f[i].p_WB.x() = i < 250 ? 8.0 : 11.5;    // past the cube's far face (11 m + hull) from frame 250
  }
  // A collision after the stop (tick 2500, frame 250) leaves the stand-off kept before it.
  std::vector<Event> events = {{9, 0.09, "soi_enter", ""}, {2500, 2.5, "collision", "obstacle 1"}};
  const auto m = computeMetrics(cubeAt10(), f, events);
  REQUIRE(m.standoff_m);
  CHECK(*m.standoff_m == Approx(1.4));
  CHECK(*m.completion_time_s == Approx(2.5));
  CHECK(m.collisions == 1);
  CHECK_FALSE(computeMetrics(Scenario{}, f, {}).completion_time_s.has_value());  // no obstacle, no task
}

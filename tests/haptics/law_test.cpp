// The cue laws and their shaping against hand-computed values and the analytic first-order step response.
#include "haptics/law.hpp"

#include <catch2/catch.hpp>
#include <cmath>

namespace {

using pav::haptics::Cue;
using pav::haptics::CueInput;
using pav::haptics::HapticLaw;
using pav::haptics::HapticsParams;
using pav::haptics::Law;

constexpr double kDt = 0.005;  // 200 Hz
constexpr double kPi = 3.14159265358979323846;

HapticsParams params(Law law) {
  HapticsParams p;
  p.law = law;
  return p;
}

CueInput force(double x, double y, double z) {
  CueInput in;
  in.F_rep_B = Eigen::Vector3d(x, y, z);
  return in;
}

}  // namespace

TEST_CASE("force law: the stick axes along F_rep, normalised by the full scale", "[unit]") {
  HapticsParams p = params(Law::kForce);
  p.force_full_scale = 10.0;
  p.gain = 1.0;
  const HapticLaw law(p);
  bool sat = true;
  // F toward -x (obstacle ahead) and +y: stick back (-pitch) and left (-roll), like the converter's
  // correction.
  const auto x = law.targets(force(-5.0, 2.0, 1.0), sat);
  CHECK(x[0] == Approx(-0.2));  // roll = -F_y / 10
  CHECK(x[1] == Approx(-0.5));  // pitch = F_x / 10
  CHECK(x[2] == Approx(0.1));   // throttle = F_z / 10
  CHECK_FALSE(sat);
  p.gain = 3.0;
  const auto y = HapticLaw(p).targets(force(-5.0, 2.0, 1.0), sat);
  CHECK(y[0] == Approx(-0.6));
  CHECK(y[1] == Approx(-1.0));  // -1.5 clipped at the saturation 1
  CHECK(y[2] == Approx(0.3));
  CHECK(sat);
}

TEST_CASE("saturation clips each channel at +-saturation and flags it", "[unit]") {
  HapticsParams p = params(Law::kForce);
  p.saturation = 0.4;
  p.cutoff_hz = 1e4;  // the filter passes the step in one tick
  p.slew_rate_per_s = 1e4;
  HapticLaw law(p);
  Cue c;
  for (int i = 0; i < 10; ++i) c = law.step(force(-30.0, -30.0, 0.0), kDt);
  CHECK(c.axes[0] == Approx(0.4));
  CHECK(c.axes[1] == Approx(-0.4));
  CHECK(c.saturated);
  for (int i = 0; i < 10; ++i) c = law.step(force(-1.0, 0.0, 0.0), kDt);
  CHECK(c.axes[1] == Approx(-0.1));
  CHECK_FALSE(c.saturated);
}

TEST_CASE("smoothing: a step gives the analytic first-order response 1 - exp(-2 pi fc t)", "[unit]") {
  HapticsParams p = params(Law::kForce);
  p.cutoff_hz = 2.0;
  p.slew_rate_per_s = 1e4;  // never limits here
  HapticLaw law(p);
  const double h = 0.5;  // F_x = 5 of full scale 10
  for (int k = 1; k <= 400; ++k) {
    const Cue c = law.step(force(5.0, 0.0, 0.0), kDt);
    const double expected = h * (1.0 - std::exp(-2.0 * kPi * p.cutoff_hz * k * kDt));
    REQUIRE(c.axes[1] == Approx(expected).margin(1e-12));
  }
  // Time constant check independent of the formula above: at t = 1 / (2 pi fc) the response is 63.2 %.
  HapticLaw fresh(p);
  const int k63 = static_cast<int>(std::lround(1.0 / (2.0 * kPi * p.cutoff_hz) / kDt));
  Cue c;
  for (int k = 0; k < k63; ++k) c = fresh.step(force(5.0, 0.0, 0.0), kDt);
  CHECK(c.axes[1] / h == Approx(1.0 - 1.0 / std::exp(1.0)).margin(0.02));
}

TEST_CASE("slew limit: a step in F_rep moves the cue at most slew_rate dt per tick", "[unit]") {
  HapticsParams p = params(Law::kForce);  // defaults: 2 Hz low-pass, 4 full scale per second
  SECTION("the limit alone: a ramp at the slew rate") {
    p.cutoff_hz = 1e4;
    HapticLaw law(p);
    for (int k = 1; k <= 60; ++k) {
      const Cue c = law.step(force(10.0, 0.0, 0.0), kDt);  // a step to full scale
      REQUIRE(c.axes[1] == Approx(std::min(1.0, 4.0 * k * kDt)).margin(1e-12));
    }
  }
  SECTION("with the filter: no tick's change exceeds the limit, up and down") {
    HapticLaw law(p);
    double prev = 0.0, max_step = 0.0;
    for (int k = 0; k < 400; ++k) {
      const double fx = k < 200 ? 10.0 : -10.0;  // a step up, then a step through zero to the other side
      const Cue c = law.step(force(fx, 0.0, 0.0), kDt);
      max_step = std::max(max_step, std::abs(c.axes[1] - prev));
      REQUIRE(std::abs(c.axes[1]) <= p.saturation);
      prev = c.axes[1];
    }
    CHECK(max_step <= p.slew_rate_per_s * kDt + 1e-12);
    CHECK(max_step == Approx(p.slew_rate_per_s * kDt));  // the limit was reached: the test could fail
  }
}

TEST_CASE("stiffness law: stiffer toward the obstacle as the potential grows", "[unit]") {
  HapticsParams p = params(Law::kStiffness);
  p.potential_full_scale = 10.0;
  p.cutoff_hz = 1e4;
  p.slew_rate_per_s = 1e4;
  HapticLaw law(p);
  CueInput in = force(-3.0, 4.0, 0.0);  // push (-F_y, F_x, F_z) = (-4, -3, 0), |push| = 5
  in.potential = 5.0;                   // level 0.5
  bool sat = false;
  const auto x = law.targets(in, sat);
  CHECK(x[0] == Approx(0.4));  // -0.5 * (-4/5): the obstacle is on the +roll side
  CHECK(x[1] == Approx(0.3));  // -0.5 * (-3/5): ahead, the +pitch side
  CHECK(x[2] == Approx(0.0));
  SECTION("a deflection toward the obstacle meets the spring") {
    in.stick = {0.5, 0.0, 0.0, 0.0};
    Cue c;
    for (int i = 0; i < 5; ++i) c = law.step(in, kDt);
    CHECK(c.axes[0] == Approx(-0.2));  // -0.4 * 0.5: pushed back to centre
    CHECK(c.stiffness[0] == Approx(0.4));
    CHECK(c.intensity == Approx(0.4));
  }
  SECTION("a deflection away from it does not") {
    in.stick = {-0.5, -0.2, 0.0, 0.0};
    Cue c;
    for (int i = 0; i < 5; ++i) c = law.step(in, kDt);
    CHECK(c.axes[0] == 0.0);
    CHECK(c.axes[1] == 0.0);
  }
  SECTION("an infinite potential (inside the braking distance) is full scale") {
    in.potential = std::numeric_limits<double>::infinity();
    const auto y = law.targets(in, sat);
    CHECK(y[0] == Approx(0.8));  // 1 * 4/5
    CHECK(sat);
  }
}

TEST_CASE("vibration law: intensity from the time to collision or the potential", "[unit]") {
  HapticsParams p = params(Law::kVibration);
  p.ttc_alert_s = 3.0;
  p.ttc_full_s = 1.0;
  bool sat = false;
  const HapticLaw law(p);
  CueInput in;
  in.ttc_s = 2.0;
  CHECK(law.targets(in, sat)[0] == Approx(0.5));
  in.ttc_s = 0.5;
  CHECK(law.targets(in, sat)[0] == Approx(1.0));
  in.ttc_s = 4.0;
  CHECK(law.targets(in, sat)[0] == 0.0);
  in.ttc_s = std::numeric_limits<double>::infinity();
  CHECK(law.targets(in, sat)[0] == 0.0);
  p.vibration_source = pav::haptics::VibrationSource::kPotential;
  p.potential_full_scale = 8.0;
  in.potential = 2.0;
  CHECK(HapticLaw(p).targets(in, sat)[0] == Approx(0.25));
}

TEST_CASE("no data or off: the targets are zero and the cue decays to exactly zero", "[unit]") {
  HapticsParams p = params(Law::kForce);
  HapticLaw law(p);
  Cue c;
  for (int i = 0; i < 100; ++i) c = law.step(force(-10.0, 0.0, 0.0), kDt);
  CHECK(c.active);
  CueInput none = force(-10.0, 0.0, 0.0);
  none.valid = false;
  for (int i = 0; i < 400; ++i) c = law.step(none, kDt);
  CHECK(c.axes[1] == 0.0);
  CHECK_FALSE(c.active);
  const CueInput nan = force(std::nan(""), 0.0, 0.0);
  c = law.step(nan, kDt);
  CHECK(std::isfinite(c.axes[1]));
  bool sat = false;
  CHECK(HapticLaw(params(Law::kOff)).targets(force(-10.0, 0.0, 0.0), sat)[1] == 0.0);
}

TEST_CASE("haptics parameters: out-of-range values are refused naming the key", "[unit]") {
  HapticsParams p;
  p.gain = -1.0;
  CHECK_THROWS_WITH(pav::haptics::validate(p), Catch::Contains("haptics.gain = -1"));
  p.gain = std::nan("");
  CHECK_THROWS_WITH(pav::haptics::validate(p), Catch::Contains("haptics.gain = nan"));
  p = HapticsParams{};
  p.ttc_full_s = 5.0;
  CHECK_THROWS_WITH(pav::haptics::validate(p), Catch::Contains("haptics.ttc_full"));
  p = HapticsParams{};
  p.cutoff_hz = 0.0;
  CHECK_THROWS_WITH(pav::haptics::validate(p), Catch::Contains("haptics.cutoff_hz = 0"));
  Law l;
  CHECK_FALSE(pav::haptics::lawFromName("forse", l));
  CHECK(pav::haptics::lawFromName("stiffness", l));
  CHECK(l == Law::kStiffness);
}

TEST_CASE("field summary: the potential and time to collision of the nearest approaching point", "[unit]") {
  pav::avoidance::FieldParams f;  // dynamic, r_soi 5, a_max 5, mu 20
  const std::vector<Eigen::Vector3f> pts{
      {3.0f, 0.0f, 0.0f}, {4.0f, 0.5f, 0.0f}, {-2.0f, 0.0f, 0.0f}, {60.0f, 0.0f, 0.0f}};
  const Eigen::Vector3d v(2.0, 0.0, 0.0);
  const auto s = pav::haptics::summarizeField(f, pts, {}, v);
  // The point at 3 m ahead: v_vo = 2, r_m = 4 / 10 = 0.4, gap 2.6: U = 20 (1/2.6 - 1/5); ttc = 3 / 2.
  CHECK(s.potential == Approx(20.0 * (1.0 / 2.6 - 1.0 / 5.0)));
  CHECK(s.ttc_s == Approx(1.5));
  // The same as the field's own per-point evaluation, maximised by brute force.
  double u = 0.0;
  for (const auto& p : pts) u = std::max(u, pav::avoidance::pointField(f, p.cast<double>(), v).potential);
  CHECK(s.potential == u);
  // A seeded cloud of many points, static and dynamic field, against brute force over every point.
  std::vector<Eigen::Vector3f> cloud;
  std::uint64_t x = 88172645463325252ull;
  const auto next = [&] {  // xorshift64: a pinned sequence
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return static_cast<float>(static_cast<double>(x >> 11) * 0x1.0p-53);
  };
  for (int i = 0; i < 3000; ++i)
    cloud.emplace_back(8.0f * next() - 2.0f, 6.0f * next() - 3.0f, 4.0f * next() - 2.0f);
  for (const auto mode : {pav::avoidance::FieldMode::kDynamic, pav::avoidance::FieldMode::kStatic}) {
    f.mode = mode;
    for (const Eigen::Vector3d& vel : {Eigen::Vector3d(2.0, 0.3, 0.0), Eigen::Vector3d(4.0, -1.0, 0.5)}) {
      double u_max = 0.0, ttc_min = std::numeric_limits<double>::infinity();
      for (const auto& p : cloud) {
        const auto pf = pav::avoidance::pointField(f, p.cast<double>(), vel);
        if (!pf.in_set) continue;
        u_max = std::max(u_max, pf.potential);
        const double v_vo = vel.dot(p.cast<double>() / pf.r_m);
        if (v_vo > 0) ttc_min = std::min(ttc_min, pf.r_m / v_vo);
      }
      const auto fast = pav::haptics::summarizeField(f, cloud, {}, vel);
      CHECK(fast.potential == u_max);
      CHECK(fast.ttc_s == Approx(ttc_min).epsilon(1e-12));
    }
  }
  f.mode = pav::avoidance::FieldMode::kDynamic;
  const auto none = pav::haptics::summarizeField(f, pts, {}, Eigen::Vector3d::Zero());
  CHECK(none.ttc_s == std::numeric_limits<double>::infinity());
}

// The improved assist's obstacle memory: which cells it keeps (the map's hash and floor decide where a cell
// is found, never which cells there are).
#include "avoidance/improved.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <vector>

namespace {

using namespace pav::avoidance;

ImprovedAssist makeAssist() {
  return ImprovedAssist(FieldParams{}, ConverterParams{}, ImprovedParams{}, 0.165, 2.0 * 9.81);
}

std::size_t remembered(ImprovedAssist& a, const std::vector<Eigen::Vector3f>& pts, double t,
                       bool valid = true) {
  a.update(pts, {}, valid, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
           t);
  return a.memorySize();
}

}  // namespace

TEST_CASE("memory cells are floor(p / cell): either side of zero are two cells", "[unit]") {
  // floor(-0.5) = floor(-0.1) = -1, floor(0.1) = floor(0.5) = 0 (cells of 0.1 m): two cells. Truncation
  // toward zero would put all four in cell 0.
  ImprovedAssist a = makeAssist();
  const std::vector<Eigen::Vector3f> pts = {
      {-0.05f, 3.0f, 0.05f}, {-0.01f, 3.0f, 0.05f}, {0.01f, 3.0f, 0.05f}, {0.05f, 3.0f, 0.05f}};
  CHECK(remembered(a, pts, 0.0) == 2);
  const std::vector<Eigen::Vector3f> neg = {{-0.15f, 3.0f, 0.05f}, {-0.11f, 3.0f, 0.05f}};
  ImprovedAssist b = makeAssist();
  CHECK(remembered(b, neg, 0.0) == 1);  // floor(-1.5) = floor(-1.1) = -2
}

TEST_CASE("a long wall along x keeps one cell per patch, tick after tick", "[unit]") {
  // 1500 cells that differ only in x (the case the old hash put in one slot): each stored once, found again
  // the next tick (no duplicates), none dropped.
  ImprovedAssist a = makeAssist();
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 1500; ++i)
    wall.emplace_back(-75.0f + 0.1f * static_cast<float>(i) + 0.05f, 1.55f, 0.55f);
  CHECK(remembered(a, wall, 0.0) == 1500);
  CHECK(remembered(a, wall, 0.005) == 1500);
  CHECK(a.last().n_dropped == 0);
}

TEST_CASE("with omni a cell not seen is dropped, and the memory serves when the sensor delivers nothing",
          "[unit]") {
  ImprovedAssist a = makeAssist();
  const std::vector<Eigen::Vector3f> two = {{2.05f, 0.05f, 0.05f}, {-2.05f, 0.05f, 0.05f}};
  CHECK(remembered(a, two, 0.0) == 2);
  const std::vector<Eigen::Vector3f> one = {{2.05f, 0.05f, 0.05f}};
  CHECK(remembered(a, one, 0.005) == 1);  // every direction in view: the other is gone
  CHECK(a.last().n_memory == 0);
  CHECK(remembered(a, {}, 0.010, false) == 1);  // no data: the remembered point enters the field
  CHECK(a.last().n_memory == 1);
  CHECK(a.last().nearest_m == Approx(std::sqrt(2.05 * 2.05 + 2 * 0.05 * 0.05)).epsilon(1e-6));
}

TEST_CASE("the slew limits the force's growth, never its release", "[unit]") {
  // Mechanism (e) of docs/field.md: a push held after its cause has gone carries the vehicle across a narrow
  // gap into the other wall. Only the slew and the 360 deg SOI on (a point behind is then seen): the field is
  // the paper's (double precision), and the oracle is the same assist without the slew.
  ImprovedParams only_slew;
  for (Switch* s : {&only_slew.memory, &only_slew.level_fov, &only_slew.no_dilution, &only_slew.standoff,
                    &only_slew.damping, &only_slew.authority, &only_slew.deflect, &only_slew.ramp})
    s->on = false;
  ImprovedParams none = only_slew;
  none.slew.on = false;
  const ConverterParams conv;
  ImprovedAssist slewed(FieldParams{}, conv, only_slew, 0.165, 2.0 * 9.81);
  ImprovedAssist raw(FieldParams{}, conv, none, 0.165, 2.0 * 9.81);
  const Eigen::Vector3d v_W(3.0, 0.0, 0.0);  // approaching a point 1.5 m ahead at 3 m/s
  const std::vector<Eigen::Vector3f> ahead = {{1.5f, 0.0f, 0.0f}};
  const auto fx = [&](ImprovedAssist& a, const std::vector<Eigen::Vector3f>& pts, double t,
                      const Eigen::Vector3d& v) {
    return a.update(pts, {}, true, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), v, t)
        .force_total_B.x();
  };
  const double dt = 0.01, target = std::max(fx(raw, ahead, 0.0, v_W), -conv.f_max.x());
  REQUIRE(target <= -0.99 * conv.f_max.x());  // the field saturates: a full step to follow
  double prev = fx(slewed, ahead, 0.0, v_W);
  CHECK(prev == 0.0);  // the first tick has no time to grow in
  int ticks = 0;
  for (; ticks < 200 && prev > target; ++ticks) {
    const double f = fx(slewed, ahead, dt * (ticks + 1), v_W);
    CHECK(prev - f <= conv.f_max.x() * dt / only_slew.slew_s + 1e-9);  // growth at F_max per slew_s at most
    prev = f;
  }
  CHECK(ticks * dt >= only_slew.slew_s * 0.99 * (-target / conv.f_max.x()) - dt);
  // The cause goes: the force is released in the same tick, not decayed over slew_s.
  const double t_gone = dt * (ticks + 1);
  CHECK(fx(slewed, {}, t_gone, v_W) == 0.0);
  CHECK(fx(raw, {}, t_gone, v_W) == 0.0);
  // A force of the other sign starts from zero and grows at the rate: the vehicle now backs onto a point
  // behind it, the push from ahead is released and the new one grows from zero by one step.
  const double step = conv.f_max.x() * dt / only_slew.slew_s;
  CHECK(fx(slewed, ahead, t_gone + dt, v_W) == Approx(-step));
  const std::vector<Eigen::Vector3f> behind = {{-1.5f, 0.0f, 0.0f}};
  REQUIRE(fx(raw, behind, t_gone + 2.0 * dt, -v_W) >= 0.99 * conv.f_max.x());
  CHECK(fx(slewed, behind, t_gone + 2.0 * dt, -v_W) == Approx(step));
}

TEST_CASE("the ground rule removes the assist's thrust cut near the ground, never the pilot's descent",
          "[unit]") {
  ImprovedAssist a = makeAssist();
  const Correction cut{0.0, 0.0, -12.0};  // roll, pitch, thrust: the field cutting thrust
  const auto at = [&](double h, double v_down) {
    a.update({}, {}, true, Eigen::Vector3d(0.0, 0.0, h), Eigen::Quaterniond::Identity(),
             Eigen::Vector3d(0.0, 0.0, -v_down), 1.0);
    return a.authority(cut, 0.0, 0.0, 2.0 * 9.81).thrust;
  };
  // Band: the stand-off (1 m) to the stand-off plus max(stand-off - hull, descent's braking distance).
  CHECK(at(0.5, 0.0) == 0.0);                                // within the stand-off: no cut at all
  CHECK(at(1.0 + 0.5 * 0.835, 0.0) == Approx(-6.0));         // half way through the band
  CHECK(at(1.9, 0.0) == -12.0);                              // beyond it: the field's
  CHECK(at(1.9, 4.0) == Approx(-12.0 * (1.9 - 1.0) / 1.6));  // descending at 4 m/s: 1.6 m of braking
  // A thrust increase is never touched (the rule only removes what would push toward the ground).
  CHECK(a.authority(Correction{0.0, 0.0, 5.0}, 0.0, 0.0, 0.0).thrust == 5.0);
}

// The safety filter (avoidance/filter.hpp): the barrier's closed form against the inequality it solves, the
// command-acceleration maps, minimal intervention (bit for bit where safe, a slide along a wall, both faces
// of a corner at once), the way back out of a pocket, and bad data.
#include "avoidance/filter.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace {

using namespace pav::avoidance;

constexpr double kG = 9.80665;
const FilterVehicle kVehicle{};
const double kHover = kVehicle.mass_kg * kG;

SafetyFilter makeFilter(FilterParams p = {}, bool fov_limited = false) {
  return SafetyFilter(p, kVehicle, FieldParams{}, ConverterParams{}, fov_limited);
}

// A wall's samples: the plane x = x0 (normal toward -x), a lattice of spacing s around the vehicle's foot.
std::vector<Eigen::Vector3f> wall(double x0, double s, double half = 4.0) {
  std::vector<Eigen::Vector3f> out;
  for (double y = -half; y <= half; y += s)
    for (double z = -half; z <= half; z += s) out.emplace_back(x0, y, z);
  return out;
}

}  // namespace

TEST_CASE("filter: the barrier's bound is the largest closing acceleration that still stops in the gap",
          "[unit]") {
  // Oracle: the inequality u T_b + u^2 / (2 a_b) <= gap - (v_n + u) T_h / 2 (u > 0) or gap - (v_n + u) T_h /
  // 2
  // >= 0 (u <= 0), with u = v_n + s T_h, solved for the largest s by bisection.
  const FilterParams p;
  auto f = makeFilter(p);
  pav::core::Rng rng(7);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const double gap = rng.uniform(-0.5, 6.0), v_n = rng.uniform(-4.0, 8.0);
    const auto ok = [&](double s) {
      const double u = v_n + s * p.horizon_s;
      const double left = gap - 0.5 * (v_n + u) * p.horizon_s;
      return u > 0.0 ? u * p.lag_s + u * u / (2.0 * p.brake_mps2) <= left : left >= 0.0;
    };
    double lo = -1e4, hi = 1e4;
    for (int i = 0; i < 200; ++i) (ok(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
    // The bound is read back through a constraint straight ahead: the filter's safe acceleration toward it.
    std::vector<Eigen::Vector3f> one{
        Eigen::Vector3f(static_cast<float>(gap + kVehicle.hull_m + p.margin_m), 0, 0)};
    FilterParams q = p;
    q.slack_m = 0.0;  // the oracle's gap is the constraint's
    q.ground.on = false;
    q.deflect.on = false;
    auto g = makeFilter(q);
    g.update(one, {}, true, {0, 0, 50}, Eigen::Quaterniond::Identity(), {v_n, 0, 0});
    // Ask for far more than the bound (or the tilt can give), then read n . a_safe where it is reachable.
    g.filter(0.0, 0.7, kHover / std::cos(0.7));
    const double got = g.last().a_safe_W.x();
    INFO("gap " << gap << " v_n " << v_n << " bound " << lo);
    // Where the bound binds (below the push asked) and the limits let the filter meet it exactly.
    if (!g.last().limited && lo < g.last().a_pilot_W.x() - 1e-6 && lo > -9.0) {
      CHECK(got == Approx(lo).margin(1e-6 * (1 + std::abs(lo))));
      ++checked;
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("filter: command and acceleration are inverse maps at any heading", "[unit]") {
  pav::core::Rng rng(3);
  auto f = makeFilter();
  for (int k = 0; k < 500; ++k) {
    const double yaw = rng.uniform(-3.1, 3.1);
    f.update({}, {}, true, {0, 0, 50}, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
             Eigen::Vector3d::Zero());
    const double roll = rng.uniform(-0.6, 0.6), pitch = rng.uniform(-0.6, 0.6),
                 thrust = rng.uniform(5.0, 70.0);
    const Eigen::Vector3d a = f.acceleration(roll, pitch, thrust);
    double r = 0, p = 0, t = 0;
    bool limited = true;
    f.command(a, r, p, t, limited);
    if (std::hypot(std::tan(roll) / std::cos(pitch), std::tan(pitch)) > 1.0)
      continue;  // beyond 45 deg of tilt
    CHECK_FALSE(limited);
    CHECK(r == Approx(roll).margin(1e-9));
    CHECK(p == Approx(pitch).margin(1e-9));
    CHECK(t == Approx(thrust).margin(1e-9));
  }
  // +pitch accelerates forward (+x at yaw 0), +roll to the right (-y): vehicle/command.hpp.
  f.update({}, {}, true, {0, 0, 50}, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  CHECK(f.acceleration(0.0, 0.3, kHover).x() > 0.0);
  CHECK(f.acceleration(0.3, 0.0, kHover).y() < 0.0);
  CHECK(f.acceleration(0.0, 0.0, kHover).norm() < 1e-12);
}

TEST_CASE("filter: a safe command passes bit for bit, nothing sensed, nothing changed", "[unit]") {
  auto f = makeFilter();
  f.update({}, {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {3, 0, 0});
  const Correction c = f.filter(0.1, 0.4, 50.0);
  CHECK(c.roll == 0.0);
  CHECK(c.pitch == 0.0);
  CHECK(c.thrust == 0.0);
  CHECK_FALSE(f.last().changed);
  // A wall 6 m ahead at 1 m/s: far beyond the barrier.
  f.update(wall(6.0, 0.4), {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0});
  const Correction d = f.filter(0.0, 0.3, kHover);
  CHECK(d.pitch == 0.0);
  CHECK_FALSE(f.last().changed);
}

TEST_CASE("filter: at a wall the push into it goes, the push along it stays (no deflection)", "[unit]") {
  FilterParams p;
  p.deflect.on = false;
  auto f = makeFilter(p);
  // 0.6 m from the wall, closing at 1 m/s: inside the barrier's reach.
  f.update(wall(0.6, 0.2), {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0});
  const double roll = 0.3, pitch = 0.4, thrust = kHover / (std::cos(0.3) * std::cos(0.4));
  const Correction c = f.filter(roll, pitch, thrust);
  REQUIRE(f.last().changed);
  const Eigen::Vector3d a0 = f.last().a_pilot_W, a = f.last().a_safe_W;
  CHECK(a.x() < 0.0);                           // braking: the gap is short
  CHECK(a.y() == Approx(a0.y()).margin(1e-9));  // the slide along the wall is the pilot's
  CHECK(a.z() == Approx(a0.z()).margin(1e-9));
  CHECK(c.pitch < 0.0);
  // The sum is the safe command.
  double r = 0, q = 0, t = 0;
  bool limited = false;
  f.command(a, r, q, t, limited);
  CHECK(roll + c.roll == Approx(r));
  CHECK(pitch + c.pitch == Approx(q));
}

TEST_CASE("filter: an inner corner binds both faces at once", "[unit]") {
  // Faces x = 0.7 and y = 0.7 (the pocket's apex ahead-left); the pilot pushes diagonally into the apex.
  FilterParams p;
  p.deflect.on = false;
  auto f = makeFilter(p);
  std::vector<Eigen::Vector3f> pts = wall(0.7, 0.2);
  for (double x = -4; x <= 0.7; x += 0.2)
    for (double z = -4; z <= 4; z += 0.2) pts.emplace_back(x, 0.7, z);
  f.update(pts, {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {0.7, 0.7, 0});
  f.filter(-0.4, 0.4, kHover / (std::cos(0.4) * std::cos(0.4)));
  const Eigen::Vector3d a = f.last().a_safe_W;
  CHECK(f.last().n_active >= 2);
  CHECK(a.x() < 0.0);
  CHECK(a.y() < 0.0);
}

TEST_CASE("filter: in a pocket the pilot can always back or climb out", "[unit]") {
  // A U: walls ahead, left and right at 0.6 m (0.135 m beyond the keep distance, hull + margin), the vehicle
  // at rest.
  auto f = makeFilter();
  std::vector<Eigen::Vector3f> pts = wall(0.6, 0.2);
  for (double x = -3; x <= 0.6; x += 0.2)
    for (double z = -3; z <= 3; z += 0.2) pts.emplace_back(x, 0.6, z), pts.emplace_back(x, -0.6, z);
  f.update(pts, {}, true, {0, 0, 5}, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  // Backing out: pitch nose up (accelerate -x): untouched.
  const Correction back = f.filter(0.0, -0.3, kHover / std::cos(0.3));
  CHECK(back.pitch == 0.0);
  CHECK(back.roll == 0.0);
  CHECK_FALSE(f.last().changed);
  // Climbing: more thrust, level: untouched.
  const Correction up = f.filter(0.0, 0.0, 1.3 * kHover);
  CHECK(up.thrust == 0.0);
  CHECK_FALSE(f.last().changed);
}

TEST_CASE("filter: the ground is a surface, the pilot can still descend slowly onto it", "[unit]") {
  FilterParams p;
  auto f = makeFilter(p);
  // 0.5 m up, sinking at 1.5 m/s, the pilot cutting thrust: the filter adds it back.
  f.update({}, {}, true, {0, 0, 0.5}, Eigen::Quaterniond::Identity(), {0, 0, -1.5});
  const Correction c = f.filter(0.0, 0.0, 0.3 * kHover);
  CHECK(c.thrust > 0.0);
  // Sinking at 0.2 m/s well above the margin: a gentle descent passes.
  f.update({}, {}, true, {0, 0, 1.5}, Eigen::Quaterniond::Identity(), {0, 0, -0.2});
  CHECK(f.filter(0.0, 0.0, 0.9 * kHover).thrust == 0.0);
}

TEST_CASE("filter: a camera's unseen directions are occupied: no fast flight backward", "[unit]") {
  auto f = makeFilter({}, true);
  // Flying backward at 4 m/s with nothing in view, the pilot still accelerating backward.
  f.update({}, {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {-4, 0, 0});
  const Correction c = f.filter(0.0, -0.3, kHover / std::cos(0.3));
  CHECK(f.last().changed);
  CHECK(c.pitch > 0.0);            // toward nose down: braking the backward flight
  auto g = makeFilter({}, false);  // the points sensor sees every way: nothing to brake for
  g.update({}, {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {-4, 0, 0});
  CHECK(g.filter(0.0, -0.3, kHover / std::cos(0.3)).pitch == 0.0);
}

TEST_CASE("filter: bad data degrades safely and is counted", "[unit]") {
  auto f = makeFilter();
  std::vector<Eigen::Vector3f> pts{{NAN, 0, 0}, {1, INFINITY, 0}, {0.6f, 0, 0}};
  REQUIRE_NOTHROW(f.update(pts, {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0}));
  CHECK(f.last().n_nonfinite == 2);
  CHECK(f.last().n_points == 1);
  // A non-finite state: no judgement, the command passes, the tick says it could not check.
  REQUIRE_NOTHROW(f.update(pts, {}, true, {NAN, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0}));
  const Correction c = f.filter(0.0, 0.3, kHover);
  CHECK(std::isfinite(c.pitch));
  // No fresh data: the last valid tick's points stay where they were in the world.
  auto g = makeFilter();
  g.update(wall(0.6, 0.2), {}, true, {0, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0});
  const std::size_t seen = g.last().n_candidates;
  g.update({}, {}, false, {0.01, 0, 10}, Eigen::Quaterniond::Identity(), {1, 0, 0});
  CHECK(g.last().n_candidates == seen);
  CHECK(g.filter(0.0, 0.4, kHover).pitch < 0.0);
}

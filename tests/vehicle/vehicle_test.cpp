#include "vehicle/vehicle.hpp"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

using pav::vehicle::Box;
using pav::vehicle::Command;
using pav::vehicle::Contact;
using pav::vehicle::eulerRpy;
using pav::vehicle::fromEulerRpy;
using pav::vehicle::Simulation;
using pav::vehicle::VehicleModel;
using pav::vehicle::VehicleState;

namespace {

constexpr double kDt = 0.001;

VehicleState hoverState(const VehicleModel& m, const Eigen::Vector3d& p_WB) {
  VehicleState s;
  s.p_WB = p_WB;
  s.rotor_thrust_n.fill(0.25 * m.mass_kg * m.gravity_mps2);
  return s;
}

double hoverThrust(const VehicleModel& m) {
  return m.mass_kg * m.gravity_mps2;
}

// Last time the signal was outside the +/-2 % band around the target.
struct StepResponse {
  double settling_time_s = 0.0;
  double peak = 0.0;
};

template <typename Signal>
StepResponse runStep(Simulation& sim, const Command& c, double duration_s, double target, Signal signal) {
  StepResponse r;
  r.peak = signal(sim.state());
  const auto steps = static_cast<int>(std::lround(duration_s / sim.dt_s()));
  for (int i = 0; i < steps; ++i) {
    sim.step(c);
    const double y = signal(sim.state());
    r.peak = std::max(r.peak, y);
    if (std::abs(y - target) > 0.02 * std::abs(target)) {
      r.settling_time_s = sim.time_s();
    }
  }
  return r;
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

bool sameBits(const VehicleState& a, const VehicleState& b) {
  bool same = true;
  for (int i = 0; i < 3; ++i) {
    same = same && bits(a.p_WB[i]) == bits(b.p_WB[i]) && bits(a.v_WB_W[i]) == bits(b.v_WB_W[i]) &&
           bits(a.w_WB_B[i]) == bits(b.w_WB_B[i]);
  }
  for (int i = 0; i < 4; ++i) {
    same = same && bits(a.q_WB.coeffs()[i]) == bits(b.q_WB.coeffs()[i]);
    same = same && bits(a.rotor_thrust_n[static_cast<std::size_t>(i)]) ==
                       bits(b.rotor_thrust_n[static_cast<std::size_t>(i)]);
  }
  return same;
}

}  // namespace

TEST_CASE("eulerRpy inverts fromEulerRpy and follows FLU signs", "[unit]") {
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-0.7, 0.6, -2.5),
                                     Eigen::Vector3d(0.0, 0.0, 3.0), Eigen::Vector3d(1.2, -1.4, 0.1)}) {
    const Eigen::Vector3d back = eulerRpy(fromEulerRpy(rpy.x(), rpy.y(), rpy.z()));
    // A handful of trig evaluations: a few ulps of pi.
    CHECK((back - rpy).norm() < 1e-12);
  }
  // Positive pitch puts the nose (+x) down; positive roll puts the right side (-y) down.
  CHECK((fromEulerRpy(0.0, 0.3, 0.0) * Eigen::Vector3d::UnitX()).z() < 0.0);
  CHECK((fromEulerRpy(0.3, 0.0, 0.0) * Eigen::Vector3d::UnitY()).z() > 0.0);
  CHECK((fromEulerRpy(0.3, 0.0, 0.0) * Eigen::Vector3d::UnitZ()).y() < 0.0);
  // Z-Y-X: yaw is applied first in the world, so it does not change the tilt.
  const Eigen::Vector3d z_B = fromEulerRpy(0.0, 0.3, 1.5708) * Eigen::Vector3d::UnitZ();
  CHECK(z_B.z() == Approx(std::cos(0.3)));
}

TEST_CASE("free fall with zero thrust follows z0 - g t^2 / 2", "[functional]") {
  VehicleModel m;
  m.drag_linear_nspm = 0.0;
  m.drag_quadratic_ns2pm2 = 0.0;
  const double z0 = 100.0;
  VehicleState s;
  s.p_WB = {0.0, 0.0, z0};
  Simulation sim(m, {}, s, kDt);

  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    sim.step(Command{});
  }
  const double g = m.gravity_mps2;
  const double t = sim.time_s();
  REQUIRE(t == static_cast<double>(n) * kDt);  // integer tick count, no accumulated sum
  // ODE integrates semi-implicit Euler (v first, then p with the new v), so
  // the exact discrete answer is z0 - g dt^2 n (n + 1) / 2. Only rounding
  // separates the two: 1e-9 m is ~1e5 ulps of 100 m over 1000 steps.
  CHECK(std::abs(sim.state().p_WB.z() - (z0 - g * kDt * kDt * n * (n + 1) / 2.0)) < 1e-9);
  CHECK(std::abs(sim.state().v_WB_W.z() - (-g * t)) < 1e-9);
  // Against the continuous law the scheme is off by exactly g t dt / 2 (4.9 mm at 1 s).
  CHECK(std::abs(sim.state().p_WB.z() - (z0 - 0.5 * g * t * t)) < 0.5 * g * t * kDt + 1e-9);
  CHECK(sim.state().p_WB.head<2>().norm() < 1e-12);
  CHECK(sim.state().q_WB.angularDistance(Eigen::Quaterniond::Identity()) < 1e-12);
  CHECK(sim.contacts().empty());
}

TEST_CASE("rotor thrust follows the exact first-order lag", "[functional]") {
  VehicleModel m;
  VehicleState s;
  s.p_WB = {0.0, 0.0, 100.0};
  Simulation sim(m, {}, s, kDt);
  const double T = 40.0;
  const int n = 20;  // one time constant
  for (int i = 0; i < n; ++i) {
    sim.step(Command{0.0, 0.0, 0.0, T});
  }
  // alpha = 1 - exp(-dt/tau) makes the sampled response equal the
  // continuous one, T (1 - exp(-t/tau)); only rounding remains.
  const double expected = 0.25 * T * (1.0 - std::exp(-sim.time_s() / m.rotor_time_constant_s));
  for (double rotor : sim.state().rotor_thrust_n) {
    CHECK(std::abs(rotor - expected) < 1e-12);
  }
}

TEST_CASE("thrust m g holds altitude and zero velocity", "[functional]") {
  VehicleModel m;
  const Eigen::Vector3d p0(1.0, -2.0, 10.0);
  Simulation sim(m, {}, hoverState(m, p0), kDt);
  const Command hover{0.0, 0.0, 0.0, hoverThrust(m)};
  double worst_dz = 0.0;
  double worst_v = 0.0;
  for (int i = 0; i < 5000; ++i) {
    sim.step(hover);
    worst_dz = std::max(worst_dz, (sim.state().p_WB - p0).norm());
    worst_v = std::max(worst_v, sim.state().v_WB_W.norm());
  }
  // Thrust and weight cancel up to rounding (~1e-14 N), so the 1 mm / 1 mm/s
  // bounds are loose on purpose: they are the requirement, not the noise.
  CHECK(worst_dz < 1e-3);
  CHECK(worst_v < 1e-3);
  CHECK(sim.time_s() == Approx(5.0));
}

TEST_CASE("attitude steps settle fast with little overshoot", "[functional]") {
  const VehicleModel m;
  const double step = 0.3;
  const Command c_thrust{0.0, 0.0, 0.0, hoverThrust(m) / std::cos(step)};
  // wn = 12 rad/s, zeta = 0.9: the PD loop alone settles to 2 % in ~0.4 s and
  // overshoots 0.15 %; the 20 ms rotor lag adds some of both. 1 s and 5 % are
  // the requirement with margin for that lag.

  SECTION("roll 0.3 rad tilts right and accelerates toward -y") {
    Simulation sim(m, {}, hoverState(m, {0.0, 0.0, 10.0}), kDt);
    Command c = c_thrust;
    c.roll_rad = step;
    const StepResponse r =
        runStep(sim, c, 2.0, step, [](const VehicleState& s) { return eulerRpy(s.q_WB).x(); });
    CHECK(r.settling_time_s < 1.0);
    CHECK(r.peak < step * 1.05);
    CHECK(std::abs(eulerRpy(sim.state().q_WB).y()) < 1e-3);
    CHECK(sim.state().v_WB_W.y() < -1.0);
    CHECK(std::abs(sim.state().v_WB_W.x()) < 0.05);
    // Vertical thrust is m g once settled. While the tilt lags the command the
    // vertical share is larger, leaving ~0.05 m/s of climb that only drag
    // (m / c1 = 16 s) removes: bound the rate, not the altitude.
    CHECK(std::abs(sim.state().v_WB_W.z()) < 0.1);
  }

  SECTION("pitch 0.3 rad puts the nose down and accelerates toward +x") {
    Simulation sim(m, {}, hoverState(m, {0.0, 0.0, 10.0}), kDt);
    Command c = c_thrust;
    c.pitch_rad = step;
    const StepResponse r =
        runStep(sim, c, 2.0, step, [](const VehicleState& s) { return eulerRpy(s.q_WB).y(); });
    CHECK(r.settling_time_s < 1.0);
    CHECK(r.peak < step * 1.05);
    CHECK(std::abs(eulerRpy(sim.state().q_WB).x()) < 1e-3);
    CHECK(sim.state().v_WB_W.x() > 1.0);
    CHECK(std::abs(sim.state().v_WB_W.y()) < 0.05);
    CHECK(std::abs(sim.state().v_WB_W.z()) < 0.1);
  }

  SECTION("yaw rate step settles and leaves the tilt alone") {
    Simulation sim(m, {}, hoverState(m, {0.0, 0.0, 10.0}), kDt);
    const double rate = 1.0;
    const Command c{0.0, 0.0, rate, hoverThrust(m)};
    const StepResponse r = runStep(sim, c, 3.0, rate, [](const VehicleState& s) { return s.w_WB_B.z(); });
    // P on rate: first order with tau = Izz / kp = 0.25 s, 2 % at ~4 tau plus the rotor lag.
    CHECK(r.settling_time_s < 1.5);
    CHECK(r.peak < rate * 1.05);
    const Eigen::Vector3d rpy = eulerRpy(sim.state().q_WB);
    CHECK(std::abs(rpy.x()) < 1e-3);
    CHECK(std::abs(rpy.y()) < 1e-3);
    CHECK(std::abs(sim.state().p_WB.z() - 10.0) < 0.01);
  }
}

TEST_CASE("a vehicle flown into a box is stopped and reports the box", "[functional]") {
  const VehicleModel m;
  Box wall;
  wall.id = 7;
  wall.center_W = {3.0, 0.0, 2.0};
  wall.size_m = {1.0, 4.0, 4.0};  // near face at x = 2.5
  Simulation sim(m, {wall}, hoverState(m, {0.0, 0.0, 2.0}), kDt);
  const double pitch = 0.3;
  const Command c{0.0, pitch, 0.0, hoverThrust(m) / std::cos(pitch)};

  bool hit_box = false;
  bool hit_other = false;
  double max_x = 0.0;
  double impact_speed = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double vx_before = sim.state().v_WB_W.x();
    sim.step(c);
    max_x = std::max(max_x, sim.state().p_WB.x());
    for (const Contact& contact : sim.contacts()) {
      if (contact.obstacle_id == wall.id) {
        if (!hit_box) {
          impact_speed = vx_before;
        }
        hit_box = true;
        // The contact point lies on the near face.
        CHECK(contact.p_W.x() == Approx(2.5).margin(0.02));
        CHECK(contact.depth_m >= 0.0);
      } else {
        hit_other = true;
      }
    }
  }
  CHECK(hit_box);
  CHECK_FALSE(hit_other);
  CHECK(impact_speed > 2.0);  // a real impact, not a gentle drift
  // The sphere's centre stays outside the face by its radius, less the
  // penetration ODE allows: one step at impact speed (~5 mm) plus the
  // surface layer. 2 cm is a clear pass/fail line against passing through.
  CHECK(max_x < 2.5 - m.arm_radius_m + 0.02);
  CHECK(sim.state().p_WB.x() < 2.5);
  CHECK(std::abs(sim.state().v_WB_W.x()) < 0.1);
}

TEST_CASE("a moving obstacle that walks into a hovering vehicle pushes it and reports itself",
          "[functional]") {
  const VehicleModel m;
  Box walker;
  walker.id = 9;
  walker.size_m = {0.4, 0.6, 1.8};
  const Eigen::Vector3d start(-2.0, 0.0, 2.0), v(1.5, 0.0, 0.0);
  Simulation sim(m, {}, hoverState(m, {0.0, 0.0, 2.0}), kDt, {walker});
  REQUIRE(sim.movingObstacles().size() == 1);
  const Command hover{0.0, 0.0, 0.0, hoverThrust(m)};
  bool hit = false;
  double first_contact_t = -1.0;
  for (int i = 0; i < 3000; ++i) {
    const double t = sim.time_s();
    sim.moveObstacle(0, start + v * t, v);
    sim.step(hover);
    for (const Contact& c : sim.contacts()) {
      REQUIRE(c.obstacle_id == walker.id);
      if (!hit) first_contact_t = sim.time_s();
      hit = true;
    }
  }
  REQUIRE(hit);
  // First touch when the walker's front face (x = -2 + 0.2 + 1.5 t) reaches the sphere (x = -arm radius).
  const double expected_t = (2.0 - 0.2 - m.arm_radius_m) / v.x();
  CHECK(first_contact_t == Approx(expected_t).margin(0.01));
  // Kinematic: the walker kept its path; the vehicle was shoved ahead of it, never through it.
  CHECK(sim.movingObstacles()[0].center_W.x() == Approx(start.x() + v.x() * sim.time_s()).margin(1e-9));
  const double front = sim.movingObstacles()[0].center_W.x() + 0.2;
  CHECK(sim.state().p_WB.x() > front);
  CHECK(sim.state().v_WB_W.x() > 1.0);
  // Bad placement (NaN) leaves the walker where it was, at rest.
  const Eigen::Vector3d before = sim.movingObstacles()[0].center_W;
  sim.moveObstacle(0, Eigen::Vector3d::Constant(std::nan("")), v);
  sim.step(hover);
  CHECK(sim.movingObstacles()[0].center_W == before);
}

TEST_CASE("the closing speed of a contact is the speed before it, analytic for a vehicle coasting into a box",
          "[functional]") {
  // Level at hover thrust, so the only horizontal force is drag: m dv/dx = -(c1 + c2 v) (v > 0), hence after
  // a gap d: c1 + c2 v = (c1 + c2 v0) exp(-c2 d / m). The contact begins when the sphere reaches the face.
  VehicleModel m;
  Box box;
  box.id = 3;
  box.center_W = {5.0, 0.0, 2.0};
  box.size_m = {2.0, 2.0, 2.0};  // near face at x = 4
  const double v0 = GENERATE(0.3, 1.8, 4.0);
  const bool drag = GENERATE(false, true);
  if (!drag) m.drag_linear_nspm = m.drag_quadratic_ns2pm2 = 0.0;
  VehicleState start = hoverState(m, {0.0, 0.0, 2.0});
  start.v_WB_W = {v0, 0.0, 0.0};
  Simulation sim(m, {box}, start, kDt);
  const Command hover{0.0, 0.0, 0.0, hoverThrust(m)};
  const double gap = 4.0 - m.arm_radius_m;
  const double c1 = m.drag_linear_nspm, c2 = m.drag_quadratic_ns2pm2;
  const double expected = drag ? ((c1 + c2 * v0) * std::exp(-c2 * gap / m.mass_kg) - c1) / c2 : v0;
  INFO("v0 " << v0 << " m/s, drag " << drag << ", analytic closing speed " << expected << " m/s");
  std::optional<Contact> first;
  for (int i = 0; i < 40000 && !first; ++i) {
    sim.step(hover);
    if (!sim.contacts().empty()) first = sim.contacts().front();
  }
  REQUIRE(first);
  CHECK(first->obstacle_id == box.id);
  // ODE's explicit step moves a position by v dt before it sees the contact: within a step's drag loss.
  CHECK(first->closing_speed_mps == Approx(expected).epsilon(2e-3));
  CHECK(first->n_W.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0), 1e-9));  // out of the near face, at the vehicle
  CHECK(first->p_W.x() == Approx(4.0).margin(0.01));
  // After the contact step the vehicle has been stopped: that speed is not the impact.
  CHECK(std::abs(sim.state().v_WB_W.x()) < 0.5 * expected);
}

TEST_CASE("a moving obstacle's own velocity is taken out of the closing speed", "[functional]") {
  // The walker approaches a hovering vehicle at 1.5 m/s; the vehicle drifts toward it at 0.5 m/s (no drag):
  // closing speed 2 m/s, the normal pointing from the walker to the vehicle (+x).
  VehicleModel m;
  m.drag_linear_nspm = m.drag_quadratic_ns2pm2 = 0.0;
  Box walker;
  walker.id = 9;
  walker.size_m = {0.4, 0.6, 1.8};
  const Eigen::Vector3d p0(-3.0, 0.0, 2.0), v(1.5, 0.0, 0.0);
  VehicleState start = hoverState(m, {0.0, 0.0, 2.0});
  start.v_WB_W = {-0.5, 0.0, 0.0};
  Simulation sim(m, {}, start, kDt, {walker});
  const Command hover{0.0, 0.0, 0.0, hoverThrust(m)};
  std::optional<Contact> first;
  for (int i = 0; i < 3000 && !first; ++i) {
    sim.moveObstacle(0, p0 + v * sim.time_s(), v);
    sim.step(hover);
    if (!sim.contacts().empty()) first = sim.contacts().front();
  }
  REQUIRE(first);
  CHECK(first->closing_speed_mps == Approx(2.0).epsilon(1e-6));
  CHECK(first->n_W.isApprox(Eigen::Vector3d(1.0, 0.0, 0.0), 1e-9));
}

TEST_CASE("ground contacts report kGroundId and hold the vehicle up", "[functional]") {
  const VehicleModel m;
  VehicleState s;
  s.p_WB = {0.0, 0.0, 0.5};
  Box far_away;
  far_away.id = 3;
  far_away.center_W = {50.0, 50.0, 5.0};
  Simulation sim(m, {far_away}, s, kDt);

  bool hit_ground = false;
  bool hit_other = false;
  for (int i = 0; i < 2000; ++i) {
    sim.step(Command{});
    for (const Contact& contact : sim.contacts()) {
      if (contact.obstacle_id == Contact::kGroundId) {
        hit_ground = true;
        CHECK(std::abs(contact.p_W.z()) < 0.02);
      } else {
        hit_other = true;
      }
    }
  }
  CHECK(hit_ground);
  CHECK_FALSE(hit_other);
  CHECK_FALSE(sim.contacts().empty());  // still resting on it
  // Resting on the sphere: centre at one radius, within the allowed penetration.
  CHECK(sim.state().p_WB.z() == Approx(m.arm_radius_m).margin(0.01));
  CHECK(sim.state().v_WB_W.norm() < 0.01);
}

TEST_CASE("two simulations with the same inputs are bit-identical", "[functional]") {
  const VehicleModel m;
  Box box;
  box.id = 1;
  box.center_W = {1.5, 0.0, 1.0};
  box.size_m = {0.5, 2.0, 2.0};
  VehicleState s;
  s.p_WB = {0.0, 0.0, 0.5};
  Simulation a(m, {box}, s, kDt);
  Simulation b(m, {box}, s, kDt);

  int contacts_seen = 0;
  for (int i = 0; i < 2000; ++i) {
    const double k = static_cast<double>(i);
    // Sink to the ground, then tilt about and drift into the box.
    const Command c{0.2 * std::sin(0.01 * k), 0.25 + 0.05 * std::cos(0.013 * k), 0.5 * std::sin(0.007 * k),
                    hoverThrust(m) * (0.95 + 0.1 * std::sin(0.005 * k))};
    a.step(c);
    b.step(c);
    contacts_seen += static_cast<int>(a.contacts().size());
    REQUIRE(a.contacts().size() == b.contacts().size());
  }
  CHECK(contacts_seen > 0);  // the scenario exercised the contact solver
  CHECK(sameBits(a.state(), b.state()));
  CHECK(bits(a.time_s()) == bits(b.time_s()));
}

TEST_CASE("contacts come in one order whatever the city around: seam, ground and walker at once",
          "[functional]") {
  // Two boxes meeting at y = 0 on the ground, a walker coming from behind: the vehicle sinks into the seam.
  const VehicleModel m;
  std::vector<Box> seam(2);
  seam[0].id = 1;
  seam[0].center_W = {1.5, 1.0, 1.0};
  seam[0].size_m = {1.0, 2.0, 2.0};
  seam[1] = seam[0];
  seam[1].id = 2;
  seam[1].center_W.y() = -1.0;
  Box walker;
  walker.id = 9;
  walker.size_m = {0.4, 0.6, 1.8};
  // The same boxes, then a city of 3000 more that never come near: the broad phase's tree is another one.
  std::vector<Box> city = seam;
  for (int i = 0; i < 3000; ++i) {
    Box b;
    b.id = 100 + i;
    b.center_W = {200.0 + 20.0 * (i % 60), -600.0 + 20.0 * (i / 60), 10.0};
    b.size_m = {10.0, 10.0, 20.0};
    city.push_back(b);
  }
  VehicleState s;
  s.p_WB = {0.0, 0.0, 0.4};
  Simulation a(m, seam, s, kDt, {walker});
  Simulation b(m, city, s, kDt, {walker});
  // One simple space's order, the one sessions were recorded with: the walker, later boxes first, the ground.
  const auto rank = [&](int id) { return id == walker.id ? 3 : id == 2 ? 2 : id == 1 ? 1 : 0; };
  bool both_boxes_at_once = false, ground = false, walked_into = false;
  for (int i = 0; i < 6000; ++i) {
    const double t = a.time_s();
    // The walker comes up behind the vehicle and stops against it.
    const bool walking = t < 4.375;
    const Eigen::Vector3d at(-3.0 + 0.8 * std::min(t, 4.375), 0.0, 0.9), v(walking ? 0.8 : 0.0, 0.0, 0.0);
    a.moveObstacle(0, at, v);
    b.moveObstacle(0, at, v);
    const Command c{0.0, 0.2, 0.0, 0.9 * hoverThrust(m)};
    a.step(c);
    b.step(c);
    REQUIRE(a.contacts().size() == b.contacts().size());
    int seen = 0;
    for (std::size_t k = 0; k < a.contacts().size(); ++k) {
      const int id = a.contacts()[k].obstacle_id;
      REQUIRE(id == b.contacts()[k].obstacle_id);
      if (k > 0) REQUIRE(rank(a.contacts()[k - 1].obstacle_id) >= rank(id));
      seen |= 1 << rank(id);
    }
    both_boxes_at_once = both_boxes_at_once || (seen & 6) == 6;
    ground = ground || (seen & 1);
    walked_into = walked_into || (seen & 8);
    REQUIRE(sameBits(a.state(), b.state()));
  }
  CHECK(both_boxes_at_once);
  CHECK(ground);
  CHECK(walked_into);
}

TEST_CASE("the constructor rejects invalid configuration by name", "[functional]") {
  using Catch::Matchers::Contains;
  const VehicleModel good;
  const VehicleState s;

  VehicleModel negative_mass = good;
  negative_mass.mass_kg = -1.0;
  CHECK_THROWS_AS(Simulation(negative_mass, {}, s, kDt), std::invalid_argument);
  CHECK_THROWS_WITH(Simulation(negative_mass, {}, s, kDt), Contains("mass_kg") && Contains("-1"));

  VehicleModel bad_inertia = good;
  bad_inertia.inertia_kgm2.y() = 0.0;
  CHECK_THROWS_WITH(Simulation(bad_inertia, {}, s, kDt), Contains("inertia_kgm2[1]"));

  VehicleModel nan_drag = good;
  nan_drag.drag_linear_nspm = std::nan("");
  CHECK_THROWS_WITH(Simulation(nan_drag, {}, s, kDt), Contains("drag_linear_nspm"));

  CHECK_THROWS_WITH(Simulation(good, {}, s, 0.0), Contains("dt_s"));

  Box flat;
  flat.id = 4;
  flat.size_m = {1.0, 1.0, 0.0};
  CHECK_THROWS_WITH(Simulation(good, {flat}, s, kDt), Contains("size_m[2]") && Contains("id 4"));

  VehicleState bad_state;
  bad_state.p_WB.x() = std::nan("");
  CHECK_THROWS_WITH(Simulation(good, {}, bad_state, kDt), Contains("p_WB"));

  // A valid configuration is accepted, and a second world can coexist with it.
  Simulation first(good, {}, s, kDt);
  Simulation second(good, {}, s, kDt);
  CHECK(first.model().mass_kg == good.mass_kg);
  CHECK(second.obstacles().empty());
}

namespace {

// The keys visitParams lists, and max_tilt as it is described (in degrees).
struct VehicleKeys {
  std::vector<std::string> keys;
  double tilt_deg = 0.0;
  template <class T>
  void operator()(const pav::core::ParamInfo& i, const T&) {
    keys.emplace_back(i.key);
  }
  void operator()(const pav::core::ParamInfo& i, pav::core::Degrees<const double> d) {
    keys.emplace_back(i.key);
    tilt_deg = d.rad * 180.0 / M_PI;
  }
};

}  // namespace

TEST_CASE("visitParams(VehicleModel) lists the scenario file's keys in order, max_tilt in degrees",
          "[unit]") {
  const VehicleModel m;
  VehicleKeys v;
  pav::vehicle::visitParams(m, v);
  CHECK(v.keys == std::vector<std::string>{"mass", "inertia", "arm_radius", "gravity", "drag_linear",
                                           "drag_quadratic", "rotor_time_constant", "yaw_moment_per_thrust",
                                           "max_thrust", "max_tilt_deg", "max_yaw_rate", "kp_tilt", "kd_tilt",
                                           "kp_yaw_rate"});
  CHECK(v.tilt_deg == Approx(45.0));
}

TEST_CASE(
    "parking the moving obstacles far from the vehicle changes no step, with two of them in contact at once",
    "[functional]") {
  // Two walkers close in on a hovering vehicle from -x and +y and press on it; 40 small boxes swing between 2
  // and 10 m from it, in and out of a 4 m parking radius (more of them parked at once than bodies are kept
  // spare). One world moves every obstacle every step, the other parks those beyond the radius.
  const VehicleModel m;
  std::vector<Box> boxes(42);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    boxes[i].id = 10 + static_cast<int>(i);
    boxes[i].size_m = i < 2 ? Eigen::Vector3d(0.4, 0.6, 1.8) : Eigen::Vector3d(0.5, 0.5, 0.5);
  }
  const Eigen::Vector3d home(0.0, 0.0, 2.0);
  const auto place = [&](std::size_t i, double t, Eigen::Vector3d& c, Eigen::Vector3d& v) {
    if (i < 2) {
      const Eigen::Vector3d dir = i == 0 ? Eigen::Vector3d(-1.0, 0.0, 0.0) : Eigen::Vector3d(0.0, 1.0, 0.0);
      const double half = i == 0 ? 0.2 : 0.3;  // the walker's half depth toward the vehicle
      // Both reach the vehicle at t = 2.5 s.
      const double stop = half + m.arm_radius_m - 0.02, d = std::max(stop, stop + 2.0 - 0.8 * t);
      c = home + d * dir;
      v = d > stop ? Eigen::Vector3d(-0.8 * dir) : Eigen::Vector3d::Zero();
      return;
    }
    const double a = static_cast<double>(i), w = 0.5;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    c = home + (6.0 + 4.0 * std::sin(w * t + a)) * dir;
    v = 4.0 * w * std::cos(w * t + a) * dir;
  };
  Simulation all(m, {}, hoverState(m, home), kDt, boxes);
  Simulation near(m, {}, hoverState(m, home), kDt, boxes);
  int both_at_once = 0;
  std::size_t most_parked = 0, parks = 0;
  std::vector<char> parked(boxes.size(), 0);
  for (int step = 0; step < 5000; ++step) {
    const double t = all.time_s();
    std::size_t n_parked = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      Eigen::Vector3d c, v;
      place(i, t, c, v);
      all.moveObstacle(i, c, v);
      if ((c - near.state().p_WB).norm() > 4.0) {
        parks += parked[i] ? 0 : 1;
        parked[i] = 1;
        near.parkObstacle(i);
        ++n_parked;
      } else {
        parked[i] = 0;
        near.moveObstacle(i, c, v);
      }
    }
    most_parked = std::max(most_parked, n_parked);
    const Command hover{0.0, 0.0, 0.0, hoverThrust(m)};
    all.step(hover);
    near.step(hover);
    REQUIRE(all.contacts().size() == near.contacts().size());
    bool first = false, second = false;
    for (std::size_t k = 0; k < all.contacts().size(); ++k) {
      const Contact &a = all.contacts()[k], &b = near.contacts()[k];
      REQUIRE(a.obstacle_id == b.obstacle_id);
      REQUIRE(a.p_W == b.p_W);
      REQUIRE(a.n_W == b.n_W);
      REQUIRE(bits(a.depth_m) == bits(b.depth_m));
      REQUIRE(bits(a.closing_speed_mps) == bits(b.closing_speed_mps));
      first = first || a.obstacle_id == 10;
      second = second || a.obstacle_id == 11;
    }
    both_at_once += first && second ? 1 : 0;
    REQUIRE(sameBits(all.state(), near.state()));
  }
  CHECK(both_at_once > 0);
  CHECK(most_parked > 16);
  CHECK(parks > 40);
}

// Wind: a hovering vehicle drifts with the mean wind as the drag law says, and the gusts have the variance
// and correlation of their Dryden (first-order) spectrum.
#include "trainer/world/wind.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/world/world.hpp"

namespace {

// The relative speed u = W - v of a level body under F = -(c1 + c2 |u|) u, from u0 at t = 0 (m du/dt =
// -(c1 + c2 u) u, separable): u(t) = c1 u0 e^{-c1 t / m} / (c1 + c2 u0 (1 - e^{-c1 t / m})).
double relativeSpeed(double u0, double t, double m, double c1, double c2) {
  const double e = std::exp(-c1 * t / m);
  return c1 * u0 * e / (c1 + c2 * u0 * (1.0 - e));
}

}  // namespace

TEST_CASE("wind: a hovering vehicle drifts with the mean wind as the drag law says", "[functional]") {
  pav::recordings::Scenario sc;
  sc.obstacles.clear();
  sc.initial_position_W = Eigen::Vector3d(0.0, 0.0, 20.0);
  sc.initial_velocity_W = Eigen::Vector3d::Zero();
  sc.wind.mean_W = Eigen::Vector3d(3.0, -4.0, 0.0);  // 5 m/s
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::OdePlant plant(sc, world);
  pav::vehicle::Command level;
  level.thrust_n = sc.vehicle.mass_kg * sc.vehicle.gravity_mps2;
  const double m = sc.vehicle.mass_kg, c1 = sc.vehicle.drag_linear_nspm,
               c2 = sc.vehicle.drag_quadratic_ns2pm2;
  const double W = sc.wind.mean_W.norm();
  const Eigen::Vector3d dir = sc.wind.mean_W / W;
  const double dt = 1.0 / sc.physics_hz;
  int checked = 0;
  for (int k = 0; k <= 60000; ++k) {
    const double t = k * dt;
    if (k % 5000 == 0) {
      const Eigen::Vector3d v = plant.state().v_WB_W;
      const double expected = W - relativeSpeed(W, t, m, c1, c2);
      INFO("t = " << t);
      REQUIRE(v.dot(dir) == Approx(expected).margin(0.01 * W));
      REQUIRE((v - v.dot(dir) * dir).norm() < 1e-6);  // along the wind only
      REQUIRE(std::abs(plant.state().p_WB.z() - 20.0) < 1e-3);
      ++checked;
    }
    plant.step(level, t);
  }
  REQUIRE(checked == 13);
  // After 60 s (about 8 time constants at the end) the vehicle moves with the air.
  REQUIRE(plant.state().v_WB_W.isApprox(sc.wind.mean_W, 0.02));
}

TEST_CASE("wind: MIL-F-8785C low-altitude intensities and scale lengths", "[unit]") {
  pav::recordings::WindSpec w;
  w.gusts = true;
  w.w20_mps = 10.0;
  w.altitude_m = 1000.0 * 0.3048;  // at 1000 ft the model is isotropic: L = 1000 ft, sigma = 0.1 w20
  auto g = pav::trainer::gustParams(w);
  REQUIRE(g.sigma_mps.x() == Approx(1.0));
  REQUIRE(g.sigma_mps.z() == Approx(1.0));
  REQUIRE(g.length_m.x() == Approx(304.8));
  REQUIRE(g.length_m.z() == Approx(304.8));
  w.altitude_m = 10.0;  // low: vertical gusts small and short, horizontal ones larger
  g = pav::trainer::gustParams(w);
  REQUIRE(g.length_m.z() == Approx(10.0));
  REQUIRE(g.length_m.x() > 5.0 * g.length_m.z());
  REQUIRE(g.sigma_mps.x() > 1.5 * g.sigma_mps.z());
  // Explicit values replace the model's, axis by axis; V is the mean wind, at least 1 m/s.
  w.sigma_mps = Eigen::Vector3d(2.0, -1.0, 0.5);
  w.mean_W = Eigen::Vector3d(0.0, 6.0, 0.0);
  g = pav::trainer::gustParams(w);
  REQUIRE(g.sigma_mps.x() == 2.0);
  REQUIRE(g.sigma_mps.z() == 0.5);
  REQUIRE(g.sigma_mps.y() > 0.0);
  REQUIRE(g.airspeed_mps == 6.0);
}

TEST_CASE("wind: gusts have the variance and autocorrelation of their spectrum, and repeat from the seed",
          "[unit]") {
  pav::recordings::WindSpec w;
  w.gusts = true;
  w.mean_W = Eigen::Vector3d(5.0, 0.0, 0.0);
  w.sigma_mps = Eigen::Vector3d(2.0, 1.0, 0.5);
  w.length_m = Eigen::Vector3d(50.0, 25.0, 10.0);  // correlation times L / V: 10 s, 5 s, 2 s
  const double dt = 0.05;
  pav::trainer::WindModel model(w, 7, dt);
  const std::size_t n = 4000000;  // 200 000 s: about 10 000 correlation times of the slowest axis
  std::vector<Eigen::Vector3d> g(n);
  for (auto& x : g) x = model.step() - w.mean_W;
  for (int i = 0; i < 3; ++i) {
    const double tau = w.length_m[i] / 5.0;
    const auto lag = static_cast<std::size_t>(std::lround(tau / dt));
    double mean = 0.0, var = 0.0, cov = 0.0;
    for (const auto& x : g) mean += x[i];
    mean /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) var += (g[k][i] - mean) * (g[k][i] - mean);
    for (std::size_t k = 0; k + lag < n; ++k) cov += (g[k][i] - mean) * (g[k + lag][i] - mean);
    var /= static_cast<double>(n);
    cov /= static_cast<double>(n - lag);
    INFO("axis " << i);
    REQUIRE(std::abs(mean) < 0.05 * w.sigma_mps[i]);
    REQUIRE(var == Approx(w.sigma_mps[i] * w.sigma_mps[i]).epsilon(0.05));
    REQUIRE(cov / var == Approx(std::exp(-1.0)).margin(0.03));  // exp(-V tau / L) at tau = L / V
  }
  pav::trainer::WindModel again(w, 7, dt), other(w, 8, dt);
  bool differs = false;
  for (std::size_t k = 0; k < 1000; ++k) {
    const Eigen::Vector3d a = again.step(), b = other.step();
    REQUIRE((a - w.mean_W) == g[k]);
    differs = differs || a != b;
  }
  REQUIRE(differs);
}

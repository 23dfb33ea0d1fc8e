// The points sensor: the static points in range through the world's grid, the moving ones with their
// velocity.
#include "trainer/session/sensor.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/world.hpp"

namespace {

using pav::recordings::ObstacleSpec;

// A row of buildings along x every 25 m, and one walker.
pav::recordings::Scenario row() {
  pav::recordings::Scenario sc;
  for (int i = 0; i < 40; ++i) {
    ObstacleSpec o;
    o.id = i + 1;
    o.center_W = Eigen::Vector3d(25.0 * i, 12.0, 10.0);
    o.size_m = Eigen::Vector3d(10, 8, 20);
    o.n_points = 20;
    o.sampling = ObstacleSpec::Sampling::kSurface;
    sc.obstacles.push_back(o);
  }
  ObstacleSpec walker;
  walker.id = 99;
  walker.center_W = Eigen::Vector3d(600, 0, 1);
  walker.velocity_W = Eigen::Vector3d(-1, 0, 0);
  walker.n_points = 30;
  sc.obstacles.insert(sc.obstacles.begin() + 7, walker);  // in the middle of the world's order
  return sc;
}

}  // namespace

TEST_CASE("points sensor: the static and the moving points within range, in the world's order", "[unit]") {
  const auto sc = row();
  const auto w = pav::trainer::buildWorld(sc);
  pav::vehicle::VehicleState s;
  s.p_WB = Eigen::Vector3d(300, 0, 5);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const double t = 2.0;
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  for (const double range : {1e4, 150.0, 40.0, 1.0}) {
    pav::trainer::PointsSensor sensor(w, range);
    const auto r = sensor.read(0, t, s);
    // The oracle: every static point, in order, kept when within range; then the walker's, riding on it (298
    // m away: seen only in the longest range).
    std::vector<Eigen::Vector3f> expect;
    for (const auto& p : w.points_W) {
      if ((p - s.p_WB).norm() <= range) expect.push_back((R_BW * (p - s.p_WB)).cast<float>());
    }
    const std::size_t n_static = expect.size();
    for (const auto& m : w.moving_points) {
      const Eigen::Vector3d d = Eigen::Vector3d(600 - t, 0, 1) + m.offset_m - s.p_WB;
      if (d.norm() <= range) expect.push_back((R_BW * d).cast<float>());
    }
    if (range == 1e4) CHECK(expect.size() == n_static + w.moving_points.size());
    if (range == 150.0) CHECK(expect.size() == n_static);
    INFO("range " << range);
    REQUIRE(r.points_B.size() == expect.size());
    for (std::size_t i = 0; i < expect.size(); ++i) REQUIRE(r.points_B[i].isApprox(expect[i], 1e-6f));
    REQUIRE(r.velocities_B.size() == expect.size());
    for (std::size_t i = 0; i < n_static; ++i) REQUIRE(r.velocities_B[i].isZero(0.0f));
    for (std::size_t i = n_static; i < expect.size(); ++i) {
      REQUIRE(r.velocities_B[i].isApprox((R_BW * Eigen::Vector3d(-1, 0, 0)).cast<float>()));
    }
    if (range == 1e4) CHECK(n_static == w.points_W.size());
    if (range == 40.0) CHECK((n_static > 0 && n_static < 100));
    if (range == 1.0) CHECK(n_static == 0);
  }
}

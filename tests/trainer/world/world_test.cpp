// The compiled world: its own copy of the scenario, one motion lookup, 16-bit labels, and the grid against
// brute force.
#include "trainer/world/world.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/random.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"

namespace {

using pav::recordings::ObstacleSpec;
using pav::recordings::Scenario;

// A random city: n boxes of random size on a square of side m, a few figures, a few moving obstacles.
Scenario randomCity(std::uint64_t seed, int n, double side_m, int moving = 3) {
  pav::core::Rng rng(seed);
  Scenario sc;
  sc.seed = seed;
  for (int i = 0; i < n; ++i) {
    ObstacleSpec o;
    o.id = i + 1;
    o.shape = i % 17 == 5 ? ObstacleSpec::Shape::kFigure : ObstacleSpec::Shape::kBox;
    o.size_m = Eigen::Vector3d(rng.uniform(0.5, 30.0), rng.uniform(0.5, 30.0), rng.uniform(1.0, 60.0));
    o.center_W = Eigen::Vector3d(rng.uniform(0.0, side_m), rng.uniform(0.0, side_m), 0.5 * o.size_m.z());
    o.n_points = 3;
    if (i < moving) o.velocity_W = Eigen::Vector3d(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), 0.0);
    sc.obstacles.push_back(o);
  }
  return sc;
}

std::vector<pav::vehicle::Box> allBoxesAt(const pav::trainer::World& w, double t) {
  std::vector<pav::vehicle::Box> all = w.boxes;
  for (const auto& b : pav::trainer::movingBoxesAt(w, t)) all.push_back(b);
  return all;
}

// A scenario with no obstacles and `n` traffic PAVs drawn from `rng`, numbered from 50000: each a random
// spawn time in [-5, 20] s, a first waypoint at 5 m/s in a 600 m square 10-60 m up, then the legs
// `legs(pav)` appends (drawing from the same `rng`). Validated.
template <class Legs>
Scenario randomTraffic(pav::core::Rng& rng, int n, Legs legs) {
  Scenario sc;
  sc.obstacles.clear();
  for (int i = 0; i < n; ++i) {
    pav::recordings::TrafficPavSpec p;
    p.id = 50000 + i;
    p.spawn_t_s = rng.uniform(-5.0, 20.0);
    Eigen::Vector3d at(rng.uniform(-300.0, 300.0), rng.uniform(-300.0, 300.0), rng.uniform(10.0, 60.0));
    p.route.push_back({at, 5.0});
    legs(p);
    sc.traffic.pavs.push_back(p);
  }
  pav::recordings::validate(sc);
  return sc;
}

}  // namespace

TEST_CASE("poseAt: constant velocity, waypoints held at both ends, a looping path", "[unit]") {
  pav::trainer::MotionScript m;
  m.center_W = Eigen::Vector3d(1, 2, 3);
  m.velocity_W = Eigen::Vector3d(0.5, 0, -1);
  auto pose = pav::trainer::poseAt(m, 2.0);
  CHECK(pose.p_W.isApprox(Eigen::Vector3d(2, 2, 1)));
  CHECK(pose.v_W == m.velocity_W);

  m.waypoints = {
      {1.0, Eigen::Vector3d(0, 0, 0)}, {3.0, Eigen::Vector3d(4, 0, 0)}, {4.0, Eigen::Vector3d(4, 2, 0)}};
  pose = pav::trainer::poseAt(m, 0.0);  // held before the first: still
  CHECK(pose.p_W == Eigen::Vector3d(0, 0, 0));
  CHECK(pose.v_W.isZero(0.0));
  pose = pav::trainer::poseAt(m, 2.0);
  CHECK(pose.p_W.isApprox(Eigen::Vector3d(2, 0, 0)));
  CHECK(pose.v_W.isApprox(Eigen::Vector3d(2, 0, 0)));
  pose = pav::trainer::poseAt(m, 3.5);
  CHECK(pose.p_W.isApprox(Eigen::Vector3d(4, 1, 0)));
  CHECK(pose.v_W.isApprox(Eigen::Vector3d(0, 2, 0)));
  pose = pav::trainer::poseAt(m, 9.0);  // held after the last: still
  CHECK(pose.p_W == Eigen::Vector3d(4, 2, 0));
  CHECK(pose.v_W.isZero(0.0));

  m.loop = true;  // period 3 s: t = 9 is t = 3, on the second leg
  pose = pav::trainer::poseAt(m, 9.5);
  CHECK(pose.p_W.isApprox(Eigen::Vector3d(4, 1, 0)));
  CHECK(pose.v_W.isApprox(Eigen::Vector3d(0, 2, 0)));
  pose = pav::trainer::poseAt(m, -0.5);  // before the start, the path runs backward in time too
  CHECK(pose.p_W.isApprox(Eigen::Vector3d(3, 0, 0)));
}

TEST_CASE("the world owns its obstacles: it outlives the scenario it was built from", "[unit]") {
  auto sc = std::make_unique<Scenario>();
  ObstacleSpec walker;
  walker.id = 7;
  walker.shape = ObstacleSpec::Shape::kFigure;
  walker.center_W = Eigen::Vector3d(5, 0, 0.875);
  walker.size_m = Eigen::Vector3d(0.3, 0.5, 1.75);
  walker.waypoints = {{0.0, Eigen::Vector3d(5, 0, 0.875)}, {10.0, Eigen::Vector3d(5, 10, 0.875)}};
  walker.textured = false;
  walker.albedo = 0.3;
  sc->obstacles.push_back(walker);
  const pav::trainer::World w = pav::trainer::buildWorld(*sc);
  sc.reset();  // gone: nothing may point into it
  REQUIRE(w.objects.size() == 1);
  const auto& o = w.objects[0];
  CHECK(o.id == 7);
  CHECK(o.moving());
  CHECK_FALSE(o.look.textured);
  CHECK(o.look.albedo == 0.3);
  CHECK(w.moving_boxes.size() == 6);  // head, torso, arms and legs
  CHECK(w.moving_boxes[2].object == 0);
  CHECK(w.moving_points.size() == 500);
  CHECK(pav::trainer::poseAt(w, 0, 5.0).p_W.isApprox(Eigen::Vector3d(5, 5, 0.875)));
  const auto boxes = pav::trainer::movingBoxesAt(w, 5.0);
  CHECK(boxes[2].center_W.isApprox(Eigen::Vector3d(5, 5, 0.875) + w.moving_boxes[2].offset_m));
  CHECK(boxes[2].id == 7);
}

TEST_CASE("labels are 16 bit: 300 obstacles get 300 labels, and past 65534 the scenario is refused",
          "[unit]") {
  Scenario sc = randomCity(3, 300, 500.0);
  const auto w = pav::trainer::buildWorld(sc);
  for (std::size_t k = 0; k < w.objects.size(); ++k)
    REQUIRE(static_cast<std::size_t>(w.objects[k].label) == k + 1);
  sc.obstacles.resize(65535, sc.obstacles.front());
  CHECK_THROWS_AS(pav::trainer::buildWorld(sc), pav::recordings::ConfigError);
}

TEST_CASE("clearance through the grid is the brute-force nearest surface, exactly, on random cities",
          "[unit]") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const int n = seed % 2 ? 400 : 37;
    const double side = seed % 3 ? 2000.0 : 80.0;
    const auto w = pav::trainer::buildWorld(randomCity(seed, n, side));
    INFO("seed " << seed << ", " << w.grid.cellsX() << " x " << w.grid.cellsY() << " cells");
    pav::core::Rng rng(seed * 77);
    for (int q = 0; q < 400; ++q) {
      // Inside the city, on its edge and far outside it, at street level and above the roofs.
      const double spread = q % 4 == 0 ? 5.0 * side : 1.2 * side;
      const Eigen::Vector3d p(rng.uniform(-spread, spread) + 0.5 * side,
                              rng.uniform(-spread, spread) + 0.5 * side,
                              rng.uniform(0.0, q % 3 ? 20.0 : 200.0));
      const double t = rng.uniform(0.0, 30.0);
      const auto fast = pav::trainer::distanceToObstacles(w, t, p);
      const auto brute = pav::trainer::distanceToBoxes(allBoxesAt(w, t), p);
      REQUIRE(fast.has_value());
      REQUIRE(*fast == *brute);
    }
  }
  // A world without obstacles has no clearance.
  CHECK_FALSE(
      pav::trainer::distanceToObstacles(pav::trainer::buildWorld(Scenario{}), 0.0, Eigen::Vector3d::Zero()));
}

TEST_CASE("the grid finds every box within a radius, and no other, each once", "[unit]") {
  pav::core::Rng rng(11);
  std::vector<pav::trainer::Aabb> boxes;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d c(rng.uniform(-500.0, 500.0), rng.uniform(-100.0, 100.0), rng.uniform(0.0, 50.0));
    const Eigen::Vector3d h(rng.uniform(0.1, 40.0), rng.uniform(0.1, 5.0), rng.uniform(0.1, 20.0));
    boxes.push_back({c - h, c + h});
  }
  const pav::trainer::BoxGrid grid(boxes);
  std::vector<std::uint32_t> found;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d p(rng.uniform(-700.0, 700.0), rng.uniform(-300.0, 300.0), rng.uniform(-10.0, 60.0));
    const double r = rng.uniform(0.0, q % 5 ? 60.0 : 900.0);
    grid.within(p, r, found);
    std::vector<std::uint32_t> brute;
    for (std::uint32_t i = 0; i < boxes.size(); ++i) {
      if ((boxes[i].min_W - p).cwiseMax(p - boxes[i].max_W).cwiseMax(0.0).squaredNorm() <= r * r)
        brute.push_back(i);
    }
    REQUIRE(found == brute);
    CHECK(std::is_sorted(found.begin(), found.end()));
  }
  grid.within(Eigen::Vector3d(5000, 0, 0), 10.0, found);
  CHECK(found.empty());
}

TEST_CASE("the traffic index: every PAV within a radius at a time is found, and clearance counts flying ones",
          "[unit]") {
  pav::core::Rng rng(31);
  Scenario sc = randomTraffic(rng, 60, [&](pav::recordings::TrafficPavSpec& p) {
    Eigen::Vector3d at = p.route.back().p_W;
    for (int k = 0; k < 3; ++k) {  // legs that turn, at different speeds
      at += Eigen::Vector3d(rng.uniform(-80.0, 80.0), rng.uniform(-80.0, 80.0), rng.uniform(-5.0, 5.0));
      p.route.push_back({at, rng.uniform(2.0, 15.0)});
    }
  });
  const auto w = pav::trainer::buildWorld(sc);
  REQUIRE(w.traffic.count == 60);
  REQUIRE(!w.traffic_index.empty());
  std::vector<std::uint32_t> found;
  std::size_t checked = 0;
  for (int q = 0; q < 400; ++q) {
    const double t = rng.uniform(-10.0, 80.0), r = rng.uniform(1.0, 120.0);
    const Eigen::Vector3d p(rng.uniform(-350.0, 350.0), rng.uniform(-350.0, 350.0), rng.uniform(0.0, 70.0));
    w.traffic_index.within(t, p, r, found);
    REQUIRE(std::is_sorted(found.begin(), found.end()));
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = w.traffic.first; k < w.traffic.first + w.traffic.count; ++k) {
      const auto& m = w.objects[k].motion;
      if (t < m.active_from_s || t >= m.active_until_s) continue;  // parked: not in the world
      const auto pose = pav::trainer::poseAt(w, k, t);
      const double d = ((pose.p_W - p).cwiseAbs() - 0.5 * w.objects[k].size_m).cwiseMax(0.0).norm();
      nearest = std::min(nearest, d);
      if (d > r) continue;
      ++checked;
      REQUIRE(std::binary_search(found.begin(), found.end(), static_cast<std::uint32_t>(k)));
    }
    // Clearance: the nearest flying PAV's surface, or none when none flies.
    const auto clearance = pav::trainer::distanceToObstacles(w, t, p);
    if (std::isfinite(nearest)) {
      REQUIRE(clearance.has_value());
      REQUIRE(*clearance == nearest);
    } else {
      REQUIRE(!clearance.has_value());
    }
  }
  CHECK(checked > 20);  // the queries did meet PAVs
}

TEST_CASE(
    "the moving obstacles' index: every one within a radius during the scenario is found, clearance exact",
    "[unit]") {
  // Constant velocities, paths held at their ends and looping paths, boxes and figures, among static boxes.
  Scenario sc;
  sc.obstacles.clear();
  sc.duration_s = 40.0;
  pav::core::Rng rng(61);
  for (int i = 0; i < 90; ++i) {
    ObstacleSpec o;
    o.id = i + 1;
    o.center_W =
        Eigen::Vector3d(rng.uniform(-200.0, 200.0), rng.uniform(-200.0, 200.0), rng.uniform(1.0, 30.0));
    o.size_m = Eigen::Vector3d(rng.uniform(0.5, 4.0), rng.uniform(0.5, 4.0), rng.uniform(0.5, 4.0));
    o.shape = i % 7 == 0 ? ObstacleSpec::Shape::kFigure : ObstacleSpec::Shape::kBox;
    o.n_points = 5;
    if (i % 3 == 0) {
      o.velocity_W = Eigen::Vector3d(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-0.5, 0.5));
    } else if (i % 3 == 1) {
      double t = rng.uniform(-5.0, 10.0);
      Eigen::Vector3d at = o.center_W;
      for (int k = 0; k < 4; ++k) {
        o.waypoints.push_back({t, at});
        t += rng.uniform(2.0, 10.0);
        at += Eigen::Vector3d(rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0), rng.uniform(-3.0, 3.0));
      }
      o.loop = i % 2 == 0;
      if (o.loop) o.waypoints.push_back({t + 20.0, o.center_W});  // a loop closes on its start
    }                                                             // else static
    sc.obstacles.push_back(o);
  }
  pav::recordings::validate(sc);
  const auto w = pav::trainer::buildWorld(sc);
  REQUIRE(w.moving_obstacles.size() == 60);
  std::vector<std::uint32_t> found;
  std::size_t checked = 0;
  for (int q = 0; q < 400; ++q) {
    const double t = rng.uniform(0.0, 40.0), r = rng.uniform(1.0, 80.0);
    const Eigen::Vector3d p(rng.uniform(-250.0, 250.0), rng.uniform(-250.0, 250.0), rng.uniform(0.0, 40.0));
    REQUIRE(w.obstacle_index.bucket(t) >= 0);
    w.obstacle_index.within(t, p, r, found);
    REQUIRE(std::is_sorted(found.begin(), found.end()));
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < w.objects.size(); ++k) {
      const auto& obj = w.objects[k];
      const Eigen::Vector3d c = obj.moving() ? pav::trainer::poseAt(w, k, t).p_W : obj.motion.center_W;
      double d = std::numeric_limits<double>::infinity();  // to its parts (the clearance)
      for (const auto& part : obj.parts)
        d = std::min(d, ((c + part.offset_m - p).cwiseAbs() - 0.5 * part.size_m).cwiseMax(0.0).norm());
      nearest = std::min(nearest, d);
      // To its size box, which holds its points.
      const double to_size = ((c - p).cwiseAbs() - 0.5 * obj.size_m).cwiseMax(0.0).norm();
      if (!obj.moving() || std::min(d, to_size) > r) continue;
      ++checked;
      REQUIRE(std::binary_search(found.begin(), found.end(), static_cast<std::uint32_t>(k)));
    }
    const auto clearance = pav::trainer::distanceToObstacles(w, t, p);
    REQUIRE(clearance.has_value());
    REQUIRE(*clearance == nearest);
  }
  CHECK(checked > 20);
  // Past the scenario's duration the index has no answer: the callers look at every obstacle.
  CHECK(w.obstacle_index.bucket(41.0) < 0);
}

TEST_CASE(
    "traffic with fly-by and fly-over turns: the index bounds it, the field's velocity is the derivative",
    "[unit]") {
  pav::core::Rng rng(47);
  Scenario sc = randomTraffic(rng, 40, [&](pav::recordings::TrafficPavSpec& p) {
    Eigen::Vector3d at = p.route.back().p_W;
    double heading = rng.uniform(0.0, 2.0 * M_PI);
    for (int k = 0; k < 4; ++k) {  // legs of 150-250 m turning up to 120 deg either way, climbing a little
      heading += rng.uniform(-2.1, 2.1);
      const double len = rng.uniform(150.0, 250.0);
      at += Eigen::Vector3d(len * std::cos(heading), len * std::sin(heading), rng.uniform(-5.0, 5.0));
      const auto turn =
          rng.uniform(0.0, 1.0) < 0.5 ? pav::recordings::Turn::kFlyBy : pav::recordings::Turn::kFlyOver;
      p.route.back().turn = p.route.size() > 1 ? turn : pav::recordings::Turn::kSharp;
      p.route.push_back({at, rng.uniform(2.0, 12.0)});
    }
  });
  const auto w = pav::trainer::buildWorld(sc);
  REQUIRE(w.traffic.count == 40);
  std::vector<std::uint32_t> found;
  std::size_t checked = 0;
  for (int q = 0; q < 400; ++q) {
    const double t = rng.uniform(-10.0, 150.0), r = rng.uniform(1.0, 120.0);
    const Eigen::Vector3d p(rng.uniform(-500.0, 500.0), rng.uniform(-500.0, 500.0), rng.uniform(0.0, 70.0));
    w.traffic_index.within(t, p, r, found);
    for (std::size_t k = w.traffic.first; k < w.traffic.first + w.traffic.count; ++k) {
      const auto& m = w.objects[k].motion;
      REQUIRE(m.path);
      if (t < m.active_from_s || t >= m.active_until_s) continue;
      const auto pose = pav::trainer::poseAt(w, k, t);
      // The true velocity is the derivative of the position (central differences).
      const double h = 1e-5;
      if (t - h >= m.active_from_s && t + h < m.active_until_s) {
        const Eigen::Vector3d fd =
            (pav::trainer::poseAt(w, k, t + h).p_W - pav::trainer::poseAt(w, k, t - h).p_W) / (2 * h);
        REQUIRE((fd - pose.v_W).norm() < 1e-4);
      }
      const double d = ((pose.p_W - p).cwiseAbs() - 0.5 * w.objects[k].size_m).cwiseMax(0.0).norm();
      if (d > r) continue;
      ++checked;
      REQUIRE(std::binary_search(found.begin(), found.end(), static_cast<std::uint32_t>(k)));
    }
  }
  CHECK(checked > 20);
}

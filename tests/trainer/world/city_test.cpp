// The city: a procedural grid is the same from the same seed and differs with another, nothing stands in a
// street, the buildings are in the world's grid, in ODE and in every sensor at the analytic distance.
#include "trainer/world/city.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/random.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace {

using pav::recordings::BuildingSpec;
using pav::recordings::CitySpec;
using pav::recordings::Scenario;

CitySpec downtown(std::uint64_t seed, int nx = 20, int ny = 15) {
  CitySpec c;
  c.grid.blocks_x = nx;
  c.grid.blocks_y = ny;
  c.grid.origin_W = Eigen::Vector2d(-100.0, -50.0);
  c.grid.block_m = Eigen::Vector2d(30.0, 25.0);
  c.grid.street_m = 12.0;
  c.grid.seed = seed;
  c.grid.vacancy = 0.1;
  c.grid.height.kind = pav::recordings::HeightDistribution::Kind::kLognormal;
  c.grid.height.min_m = 8.0;
  c.grid.height.max_m = 150.0;
  return c;
}

pav::vehicle::VehicleState at(const Eigen::Vector3d& p_W) {
  pav::vehicle::VehicleState s;
  s.p_WB = p_W;
  return s;
}

// One building whose -x face is at x = 10: a vehicle at the origin, 5 m up, faces it.
Scenario oneBuilding() {
  Scenario sc;
  sc.obstacles.clear();
  BuildingSpec b;
  b.id = 7;
  b.center_W = Eigen::Vector2d(20.0, 0.0);
  b.size_m = Eigen::Vector2d(20.0, 30.0);
  b.top_m = 40.0;
  sc.city.buildings.push_back(b);
  sc.city.point_spacing_m = 0.5;
  sc.city.point_range_m = 15.0;
  sc.initial_position_W = Eigen::Vector3d(0.0, 0.0, 5.0);
  return sc;
}

}  // namespace

TEST_CASE("city grid: the same seed gives the same city, another seed another", "[unit]") {
  const auto a = pav::trainer::cityBuildings(downtown(7));
  const auto b = pav::trainer::cityBuildings(downtown(7));
  const auto c = pav::trainer::cityBuildings(downtown(8));
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].id == b[i].id);
    REQUIRE(a[i].center_W == b[i].center_W);
    REQUIRE(a[i].top_m == b[i].top_m);
  }
  // Another seed: other heights (and other vacant blocks) over 300 blocks.
  std::size_t same = 0;
  for (const auto& x : a) {
    for (const auto& y : c) {
      if (x.id == y.id && x.top_m == y.top_m) ++same;
    }
  }
  REQUIRE(same < a.size() / 10);
  // About a tenth of the blocks vacant, heights in range, the lognormal's median near its parameter.
  REQUIRE(a.size() > 240);
  REQUIRE(a.size() < 295);
  std::vector<double> h;
  for (const auto& x : a) {
    REQUIRE(x.top_m >= 8.0);
    REQUIRE(x.top_m <= 150.0);
    h.push_back(x.top_m);
  }
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  REQUIRE(h[h.size() / 2] == Approx(25.0).epsilon(0.15));
}

TEST_CASE("city grid: no building stands in a street", "[unit]") {
  const CitySpec spec = downtown(3, 30, 30);
  const auto buildings = pav::trainer::cityBuildings(spec);
  const double pitch_x = spec.grid.block_m.x() + spec.grid.street_m;
  const double pitch_y = spec.grid.block_m.y() + spec.grid.street_m;
  // A street is the strip between one block's edge and the next block's: sample points across every street
  // crossing the city and check no footprint contains one, and that footprints never overlap.
  for (const auto& b : buildings) {
    const Eigen::Vector2d lo = b.center_W - 0.5 * b.size_m, hi = b.center_W + 0.5 * b.size_m;
    for (int k = 0; k < spec.grid.blocks_x; ++k) {
      const double street_x0 = spec.grid.origin_W.x() + k * pitch_x + spec.grid.block_m.x();
      for (double f : {0.001, 0.5, 0.999}) {
        const double x = street_x0 + f * spec.grid.street_m;
        REQUIRE_FALSE((x > lo.x() && x < hi.x()));
      }
    }
    for (int k = 0; k < spec.grid.blocks_y; ++k) {
      const double street_y0 = spec.grid.origin_W.y() + k * pitch_y + spec.grid.block_m.y();
      for (double f : {0.001, 0.5, 0.999}) {
        const double y = street_y0 + f * spec.grid.street_m;
        REQUIRE_FALSE((y > lo.y() && y < hi.y()));
      }
    }
  }
  // Each pair of neighbours is a street apart, exactly.
  REQUIRE(buildings.size() > 2);
  for (std::size_t i = 1; i < buildings.size(); ++i) {
    const auto& p = buildings[i - 1];
    const auto& q = buildings[i];
    if (q.center_W.y() != p.center_W.y()) continue;
    const double gap = (q.center_W.x() - 0.5 * q.size_m.x()) - (p.center_W.x() + 0.5 * p.size_m.x());
    REQUIRE(gap >= spec.grid.street_m - 1e-9);
  }
}

TEST_CASE("city: buildings are static objects of the world, in its grid, after the obstacles", "[unit]") {
  Scenario sc;
  sc.city = downtown(5, 10, 10);
  const auto world = pav::trainer::buildWorld(sc);
  const auto buildings = pav::trainer::cityBuildings(sc.city);
  REQUIRE(world.n_buildings == buildings.size());
  REQUIRE(world.objects.size() == sc.obstacles.size() + buildings.size());
  REQUIRE(world.grid.size() == world.objects.size());
  // The clearance through the grid matches every box, at points in streets and above roofs.
  pav::core::Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(rng.uniform(-150.0, 400.0), rng.uniform(-100.0, 350.0), rng.uniform(0.5, 170.0));
    const auto fast = pav::trainer::distanceToObstacles(world, 0.0, p);
    const auto slow = pav::trainer::distanceToBoxes(world.boxes, p);
    REQUIRE(fast.has_value());
    REQUIRE(*fast == *slow);
  }
}

TEST_CASE("face lattice: every point on a visible face, within range, spaced as asked", "[unit]") {
  const Eigen::Vector3d lo(10.0, -15.0, 0.0), hi(30.0, 15.0, 40.0);
  const Eigen::Vector3d p(0.0, 0.0, 5.0);
  std::vector<Eigen::Vector3d> pts;
  pav::trainer::appendFacePoints(lo, hi, 0.5, false, p, 15.0, pts);
  REQUIRE_FALSE(pts.empty());
  double nearest = 1e9;
  for (const auto& q : pts) {
    REQUIRE(q.x() == 10.0);  // only the -x face faces the vehicle
    REQUIRE((q - p).norm() <= 15.0);
    nearest = std::min(nearest, (q - p).norm());
  }
  // The disc of radius sqrt(15^2 - 10^2) on the face, at 4 points per m^2 (clipped by the ground at z = 0).
  const double rr = std::sqrt(15.0 * 15.0 - 10.0 * 10.0);
  const double h = 5.0;  // the disc's centre is 5 m above the face's bottom edge
  const double segment = rr * rr * std::acos(h / rr) - h * std::sqrt(rr * rr - h * h);
  const double area = M_PI * rr * rr - segment;
  REQUIRE(static_cast<double>(pts.size()) == Approx(4.0 * area).epsilon(0.05));
  // The nearest lattice point: the face at 10 m, at most half a cell's diagonal off the foot.
  REQUIRE(nearest >= 10.0);
  REQUIRE(nearest <= std::hypot(10.0, 0.25 * std::sqrt(2.0)) + 1e-12);
  // Inside the box or behind it nothing is seen; out of range nothing either.
  pts.clear();
  pav::trainer::appendFacePoints(lo, hi, 0.5, false, Eigen::Vector3d(20.0, 0.0, 5.0), 15.0, pts);
  REQUIRE(pts.empty());
  pav::trainer::appendFacePoints(lo, hi, 0.5, false, Eigen::Vector3d(-6.0, 0.0, 5.0), 15.0, pts);
  REQUIRE(pts.empty());
}

TEST_CASE("points sensor: a building face at the analytic distance, fixed in the world", "[unit]") {
  const Scenario sc = oneBuilding();
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::PointsSensor sensor(world, sc.sensor.far_m);
  const auto r = sensor.read(0, 0.0, at(Eigen::Vector3d(0.0, 0.0, 5.0)));
  REQUIRE(r.points_B.size() > 500);
  float min_x = 1e9f;
  for (const auto& p : r.points_B) {
    REQUIRE(p.x() == Approx(10.0).margin(1e-5));  // body frame = world frame here: the face is at x = 10
    min_x = std::min(min_x, p.x());
  }
  // Moving 1 m closer moves every point 1 m closer in the body frame: the lattice is fixed in the world.
  std::vector<Eigen::Vector3f> first(r.points_B.begin(), r.points_B.end());
  const auto r2 = sensor.read(1, 0.005, at(Eigen::Vector3d(1.0, 0.0, 5.0)));
  // (the disc grows as the face comes closer: the points also in range of the first position are the same)
  std::size_t matched = 0, both = 0;
  for (const auto& p : r2.points_B) {
    REQUIRE(p.x() == Approx(9.0).margin(1e-5));
    const Eigen::Vector3f back = p + Eigen::Vector3f(1.0f, 0.0f, 0.0f);
    if (back.norm() > 15.0f - 1e-3f) continue;
    ++both;
    if (std::any_of(first.begin(), first.end(), [&](const auto& q) { return (q - back).norm() < 1e-4f; }))
      ++matched;
  }
  REQUIRE(both > 500);
  REQUIRE(matched == both);
}

TEST_CASE("depth sensor: the rendered building face at the analytic distance", "[functional]") {
  Scenario sc = oneBuilding();
  sc.sensor.type = pav::recordings::SensorSpec::Type::kDepth;
  sc.sensor.rate_hz = 20.0;
  sc.sensor.filter.pixel_stride = 4;
  sc.scene.ground = pav::recordings::SceneSpec::Ground::kNone;
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::DepthSensor sensor(sc, world);
  const auto r = sensor.read(0, 0.0, at(Eigen::Vector3d(0.0, 0.0, 5.0)));
  REQUIRE(r.valid);
  REQUIRE(r.points_B.size() > 100);
  // Every point the camera sees is on the face x = 10 (body frame), within the depth buffer's precision and
  // the voxel filter's leaf.
  const double leaf = sc.sensor.filter.voxel_leaf_m;
  for (const auto& p : r.points_B) REQUIRE(p.x() == Approx(10.0).margin(0.5 * leaf + 0.02));
}

TEST_CASE("ODE: the vehicle flown into a building collides with it, by its id", "[functional]") {
  Scenario sc = oneBuilding();
  sc.initial_velocity_W = Eigen::Vector3d(4.0, 0.0, 0.0);
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::OdePlant plant(sc, world);
  pav::vehicle::Command hover;
  hover.thrust_n = sc.vehicle.mass_kg * sc.vehicle.gravity_mps2;
  bool hit = false;
  for (int k = 0; k < 5000 && !hit; ++k) {
    plant.step(hover, k * 1e-3);
    for (int id : plant.contactIds()) hit = hit || id == 7;
  }
  REQUIRE(hit);
  REQUIRE(plant.state().p_WB.x() < 10.0);  // stopped at the face, not through it
}

TEST_CASE("building outlines: every footprint from above, from the side those near the path", "[unit]") {
  BuildingSpec near_box, far_box, prism;
  near_box.center_W = {10.0, 0.0}, near_box.size_m = {4.0, 6.0}, near_box.top_m = 20.0;
  far_box.center_W = {10.0, 40.0}, far_box.size_m = {4.0, 4.0}, far_box.top_m = 40.0;
  prism.center_W = {30.0, 16.0}, prism.size_m = {10.0, 10.0}, prism.top_m = 10.0;  // its bounding box
  prism.footprint_W = {{25.0, 11.0}, {35.0, 11.0}, {35.0, 14.0}, {28.0, 14.0}, {28.0, 21.0}, {25.0, 21.0}};
  const std::vector<BuildingSpec> city = {near_box, far_box, prism};
  const std::vector<Eigen::Vector3d> path = {{0.0, 0.0, 1.0}, {20.0, 0.0, 1.0}};
  const auto top = pav::trainer::buildingOutlines(city, false, path);
  REQUIRE(top.size() == 3);
  CHECK(top[0].rectangle);
  CHECK(top[0].corners.front() == Eigen::Vector2d(8.0, -3.0));
  CHECK(top[0].corners[2] == Eigen::Vector2d(12.0, 3.0));
  CHECK(top[1].height_share == 1.0);  // the tallest
  CHECK(top[0].height_share == 0.5);
  CHECK(!top[2].rectangle);
  CHECK(top[2].corners == prism.footprint_W);  // the L as it stands, not its box
  // From the side: brute force over the path's points, the horizontal gap to each box within 15 m.
  const auto side = pav::trainer::buildingOutlines(city, true, path);
  std::size_t expected = 0;
  for (const auto& b : city) {
    bool near = false;
    for (double x = 0.0; x <= 20.0; x += 20.0) {
      const double dx = std::max(std::abs(x - b.center_W.x()) - 0.5 * b.size_m.x(), 0.0);
      const double dy = std::max(std::abs(0.0 - b.center_W.y()) - 0.5 * b.size_m.y(), 0.0);
      near = near || std::hypot(dx, dy) <= 15.0;
    }
    expected += near ? 1 : 0;
  }
  CHECK(expected == 2);  // the far box (37 m off) is not
  REQUIRE(side.size() == expected);
  CHECK(side[0].corners.front() == Eigen::Vector2d(8.0, 0.0));  // x span from base ...
  CHECK(side[0].corners[2] == Eigen::Vector2d(12.0, 20.0));     // ... to top
}

// Buildings over footprint polygons: an L-shaped prism. Validation of footprints, the exact
// clearance against brute-force sampling of its surface, the points sensor's lattice on it, ODE's trimesh
// (the vehicle flown into the concave corner collides where the walls are, not at the bounding box), and the
// render (the notch of the L shows the ground, the L its label).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "input/autopilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/polygon.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/render/gl/scene.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

// An L: 20 x 20 m with the 12 x 12 m quadrant x, y > 8 cut away (the concave corner at (8, 8)), 0-15 m.
const std::vector<Eigen::Vector2d> kL = {{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}};

pav::recordings::Scenario withL(bool clockwise = false) {
  pav::recordings::Scenario sc;
  sc.obstacles.clear();
  pav::recordings::BuildingSpec b;
  b.id = 4242;
  b.footprint_W = kL;
  if (clockwise) std::reverse(b.footprint_W.begin(), b.footprint_W.end());
  b.center_W = Eigen::Vector2d(10, 10);
  b.size_m = Eigen::Vector2d(20, 20);
  b.base_m = 0.0;
  b.top_m = 15.0;
  sc.city.buildings.push_back(b);
  return sc;
}

// The surface of the L sampled on a fine lattice: walls, roof and floor.
std::vector<Eigen::Vector3d> surfaceSamples(double step) {
  std::vector<Eigen::Vector3d> s;
  for (std::size_t i = 0; i < kL.size(); ++i) {
    const Eigen::Vector2d a = kL[i], b = kL[(i + 1) % kL.size()];
    const int n = static_cast<int>(std::ceil((b - a).norm() / step));
    for (int k = 0; k <= n; ++k)
      for (double z = 0.0; z <= 15.0 + 1e-9; z += step) {
        const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n);
        s.emplace_back(q.x(), q.y(), z);
      }
  }
  for (double x = 0.0; x <= 20.0 + 1e-9; x += step)
    for (double y = 0.0; y <= 20.0 + 1e-9; y += step)
      if (x <= 8.0 + 1e-9 || y <= 8.0 + 1e-9) {
        s.emplace_back(x, y, 15.0);
        s.emplace_back(x, y, 0.0);
      }
  return s;
}

}  // namespace

TEST_CASE("footprints: a simple polygon is accepted, a crossing, degenerate or short one refused by name",
          "[unit]") {
  using pav::recordings::polygonProblem;
  CHECK(polygonProblem(kL).empty());
  CHECK(polygonProblem({{0, 0}, {1, 0}}) == "needs at least three vertices");
  CHECK(polygonProblem({{0, 0}, {1, 0}, {2, 0}}) == "has no area");
  CHECK_THAT(polygonProblem({{0, 0}, {10, 10}, {10, 0}, {0, 6}}), Catch::Contains("cross"));  // a bow tie
  CHECK_THAT(polygonProblem({{0, 0}, {10, 0}, {10, 10}, {0, 0}}), Catch::Contains("coincide"));
  CHECK_THAT(polygonProblem({{0, 0}, {std::nan(""), 0}, {1, 1}}), Catch::Contains("not finite"));
  // Ear clipping covers the L with n - 2 triangles of its total area.
  const auto t = pav::recordings::triangulate(kL);
  REQUIRE(t.size() == 4);
  double area = 0.0;
  for (const auto& tri : t) area += 0.5 * pav::recordings::signedArea2({kL[tri[0]], kL[tri[1]], kL[tri[2]]});
  CHECK(area == Approx(20.0 * 20.0 - 12.0 * 12.0));

  // In a scenario file: the building's field, the value and the rule, exit 2 from the CLI's reader.
  auto sc = withL();
  sc.city.buildings[0].footprint_W = {{0, 0}, {10, 10}, {10, 0}, {0, 6}};
  try {
    pav::recordings::validate(sc);
    FAIL("a bow tie was accepted");
  } catch (const std::exception& e) {
    CHECK_THAT(e.what(), Catch::Contains("city.buildings[0].footprint"));
    CHECK_THAT(e.what(), Catch::Contains("cross"));
  }
}

TEST_CASE("footprints: the clearance to an L-shaped prism is exact (against brute-force surface sampling)",
          "[unit]") {
  for (const bool cw : {false, true}) {
    const auto world = pav::trainer::buildWorld(withL(cw));
    REQUIRE(world.prisms.size() == 1);
    REQUIRE(world.boxes.empty());
    const auto samples = surfaceSamples(0.05);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-6.0, 26.0), z(-3.0, 21.0);
    for (int n = 0; n < 300; ++n) {
      const Eigen::Vector3d p(u(rng), u(rng), z(rng));
      const double got = *pav::trainer::distanceToObstacles(world, 0.0, p);
      const bool inside = (p.x() > 0 && p.x() < 20 && p.y() > 0 && p.y() < 20 && (p.x() < 8 || p.y() < 8) &&
                           p.z() > 0 && p.z() < 15);
      double brute = std::numeric_limits<double>::infinity();
      for (const auto& s : samples) brute = std::min(brute, (s - p).norm());
      INFO("p = " << p.transpose() << ", clockwise " << cw);
      if (inside) {
        CHECK(got == 0.0);
      } else {
        // The samples lie on the surface 5 cm apart: the nearest is at most 0.05 * sqrt(2) / 2 farther.
        CHECK(got <= brute + 1e-9);
        CHECK(got >= brute - 0.036);
      }
    }
  }
}

TEST_CASE("footprints: the points sensor samples the L's walls and roof, on its surface, facing the vehicle",
          "[unit]") {
  const auto world = pav::trainer::buildWorld(withL());
  const auto& pr = world.prisms[0];
  // In the notch, 2 m out from both inner walls: it sees those two walls (and nothing of the outer ones).
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d at(10, 10, 5);
  pav::trainer::appendPrismPoints(pr, 1.0, false, at, 6.0, pts);
  REQUIRE(!pts.empty());
  bool wall_x = false, wall_y = false;
  for (const auto& q : pts) {
    CHECK(pav::recordings::distanceToPrism(pr.footprint_W, pr.base_m, pr.top_m, q) < 1e-9);
    CHECK((q - at).norm() <= 6.0 + 1e-9);
    wall_x = wall_x || std::abs(q.x() - 8.0) < 1e-9;
    wall_y = wall_y || std::abs(q.y() - 8.0) < 1e-9;
    CHECK((std::abs(q.x() - 8.0) < 1e-9 || std::abs(q.y() - 8.0) < 1e-9));  // only the inner walls
  }
  CHECK(wall_x);
  CHECK(wall_y);
  // Above the roof of the L's arm: roof points on the footprint only (inside it, or on its boundary where a
  // cell reaches past it).
  pts.clear();
  pav::trainer::appendPrismPoints(pr, 1.0, false, Eigen::Vector3d(6, 14, 17), 5.0, pts);
  REQUIRE(!pts.empty());
  for (const auto& q : pts) {
    if (q.z() == 15.0) CHECK(pav::recordings::distanceToPrism(pr.footprint_W, pr.base_m, pr.top_m, q) < 1e-9);
  }
}

TEST_CASE("footprints: every spot of a random prism's walls and roof is within spacing / sqrt 2 of a sample",
          "[unit]") {
  // The safety filter's assumption A1 (docs/field.md): brute force over random spots of random star-shaped
  // and convex prisms at random spacings, each spot against the samples a vehicle a hull's length off it
  // receives.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int spots = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + static_cast<int>(u(rng) * 8.0);
    const double R = 1.0 + 6.0 * u(rng), spacing = 0.2 + 0.8 * u(rng), phase = 6.283 * u(rng);
    const bool convex = u(rng) < 0.5;
    pav::trainer::Prism pr;
    for (int k = 0; k < n; ++k) {
      const double a = phase + 6.283185307179586 * (k + 0.05 + 0.9 * u(rng)) / n;
      const double r = convex ? R : R * (0.35 + 0.65 * u(rng));
      pr.footprint_W.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    pr.footprint_W = pav::recordings::counterClockwise(pr.footprint_W);
    pr.base_m = u(rng) < 0.3 ? 1.0 + 2.0 * u(rng) : 0.0;
    pr.top_m = pr.base_m + 0.5 + 8.0 * u(rng);
    const auto& f = pr.footprint_W;
    for (int k = 0; k < 40; ++k) {
      Eigen::Vector3d spot, normal;
      if (u(rng) < 0.5) {  // a wall
        const std::size_t i = static_cast<std::size_t>(u(rng) * static_cast<double>(f.size())) % f.size();
        const Eigen::Vector2d a = f[i], b = f[(i + 1) % f.size()], e = (b - a).normalized();
        const Eigen::Vector2d q = a + u(rng) * (b - a);
        spot = {q.x(), q.y(), pr.base_m + u(rng) * (pr.top_m - pr.base_m)};
        normal = {e.y(), -e.x(), 0.0};
      } else {  // the roof
        Eigen::Vector2d q;
        do {
          q = {R * (2.0 * u(rng) - 1.0), R * (2.0 * u(rng) - 1.0)};
        } while (!pav::recordings::insidePolygon(f, q));
        spot = {q.x(), q.y(), pr.top_m};
        normal = Eigen::Vector3d::UnitZ();
      }
      const Eigen::Vector3d at = spot + 0.165 * normal;
      // Another part of a concave footprint may stand in front of this wall: skip a blocked view.
      if (pav::recordings::distanceToPrism(f, pr.base_m, pr.top_m, at) < 0.165 - 1e-6) continue;
      std::vector<Eigen::Vector3d> pts;
      pav::trainer::appendPrismPoints(pr, spacing, pr.base_m > 0.0, at, 4.0, pts);
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& p : pts) nearest = std::min(nearest, (p - spot).norm());
      INFO("trial " << trial << " spot " << spot.transpose() << " spacing " << spacing);
      CHECK(nearest <= spacing / std::sqrt(2.0) + 1e-9);
      ++spots;
    }
  }
  CHECK(spots > 1500);
}

TEST_CASE("footprints: flown into the L's concave corner, the vehicle collides at its walls (ODE trimesh)",
          "[functional]") {
  auto sc = withL();
  sc.assist = false;
  sc.duration_s = 12.0;
  // Inside the L's bounding box from the start, in the notch: a box would have it in contact at once.
  sc.initial_position_W = Eigen::Vector3d(16, 16, 5);
  sc.initial_velocity_W.setZero();
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::AutopilotParams ap;
  ap.waypoints_W = {{4, 4, 5}};  // through the corner at (8, 8)
  ap.speed_mps = 1.5;
  pav::input::Autopilot pilot(ap, sc.vehicle);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  const auto s = pav::trainer::runSession(sc, world, pilot, *sensor);
  const pav::recordings::Event* hit = nullptr;
  for (const auto& e : s.events)
    if (e.type == pav::recordings::events::kCollision && !hit) hit = &e;
  REQUIRE(hit);
  REQUIRE(hit->impact);
  CHECK(hit->impact->obstacle_id == 4242);
  CHECK(hit->t_s > 3.0);  // it flew ~11 m of the notch first (at the bounding box it would be at once)
  const Eigen::Vector3d c = hit->impact->p_W;
  INFO("contact at " << c.transpose() << ", normal " << hit->impact->n_W.transpose());
  // On an inner wall, near the corner, at flight height; the normal out of that wall.
  const bool on_x = std::abs(c.x() - 8.0) < 0.02, on_y = std::abs(c.y() - 8.0) < 0.02;
  CHECK((on_x || on_y));
  CHECK((c.head<2>() - Eigen::Vector2d(8, 8)).norm() < 0.6);
  CHECK(c.z() == Approx(5.0).margin(0.5));
  const Eigen::Vector3d n = hit->impact->n_W;
  CHECK((on_x ? n.x() : n.y()) > 0.9);
  // Never through a wall: the vehicle stays in the notch.
  for (const auto& f : s.frames) CHECK((f.p_WB.x() > 8.0 || f.p_WB.y() > 8.0));
}

TEST_CASE("footprints: the render draws the L, not its bounding box: the notch shows the ground",
          "[functional]") {
  const auto sc = withL();
  const auto world = pav::trainer::buildWorld(sc);
  pav::avoidance::PinholeCamera cam;  // 752 x 480
  pav::trainer::Renderer r(cam, pav::trainer::renderOptions(sc));
  // Straight down from 60 m over (10, 10): optical z = world -z, optical x = world +x, optical y = world -y.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = Eigen::Vector3d(10, 10, 60);
  pav::trainer::EyeImage img;
  r.render(pav::trainer::sceneAt(sc, world, 0.0), X, img, true, true);
  const auto label = [&](double x, double y) {
    const Eigen::Vector3d p_C = X.inverse() * Eigen::Vector3d(x, y, 15.0);
    const int u = static_cast<int>(std::lround(cam.fx() * p_C.x() / p_C.z() + cam.cx()));
    const int v = static_cast<int>(std::lround(cam.fx() * p_C.y() / p_C.z() + cam.cy()));
    return img.labels[static_cast<std::size_t>(v) * static_cast<std::size_t>(img.width) +
                      static_cast<std::size_t>(u)];
  };
  const std::uint16_t building = world.objects[0].label;
  CHECK(label(4, 4) == building);
  CHECK(label(16, 4) == building);
  CHECK(label(4, 16) == building);
  CHECK(label(14, 14) == pav::trainer::kGroundLabel);  // the notch: inside the bounding box, not the L
  CHECK(img.depth_m[static_cast<std::size_t>(img.height / 2) * static_cast<std::size_t>(img.width) +
                    static_cast<std::size_t>(img.width / 2)] > 45.0f);  // (10, 10) is in the notch
  if (const char* out = std::getenv("PAV_PRISM_PGM")) {                 // for a person to look at
    std::ofstream f(out, std::ios::binary);
    f << "P5\n" << img.width << " " << img.height << "\n255\n";
    f.write(reinterpret_cast<const char*>(img.grey.data()), static_cast<std::streamsize>(img.grey.size()));
  }
}

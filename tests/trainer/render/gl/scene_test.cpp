// The world -> render adapter: the scene a camera sees, and the same scene culled to the cameras' reach.
#include "trainer/render/gl/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/world.hpp"

using pav::recordings::Scenario;

TEST_CASE("a scene culled to the cameras' reach renders the same bits from far fewer boxes", "[functional]") {
  // A city block by block, 40 x 40 houses at 25 m, the vehicle down a street in the middle of it.
  Scenario sc;
  sc.scene.ground = pav::recordings::SceneSpec::Ground::kTextured;
  sc.sensor.far_m = 120.0;
  for (int i = 0; i < 1600; ++i) {
    pav::recordings::ObstacleSpec house;
    house.id = i + 1;
    house.n_points = 0;
    house.size_m = Eigen::Vector3d(12, 12, 6.0 + (i * 7) % 20);
    house.center_W = Eigen::Vector3d(25.0 * (i / 40), 12.5 + 25.0 * (i % 40 - 20), 0.5 * house.size_m.z());
    if (i == 700) house.velocity_W = Eigen::Vector3d(1, 0, 0);  // one of them moves: never culled
    sc.obstacles.push_back(house);
  }
  const auto world = pav::trainer::buildWorld(sc);
  pav::vehicle::VehicleState s;
  s.p_WB = Eigen::Vector3d(480, 0, 8);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const auto full = pav::trainer::sceneAt(sc, world, 1.0);
  const auto culled = pav::trainer::sceneAt(sc, world, 1.0, s.p_WB, pav::trainer::viewRadius(sc.sensor));
  INFO(culled.boxes.size() << " of " << full.boxes.size() << " boxes");
  CHECK(culled.boxes.size() < full.boxes.size() / 4);
  pav::trainer::RenderOptions options;
  options.far_m = sc.sensor.far_m;
  pav::trainer::Renderer renderer(sc.sensor.rig.camera, options);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = s.q_WB.toRotationMatrix();
  X_WB.translation() = s.p_WB;
  for (const auto& X_BC : {sc.sensor.rig.X_BL(), sc.sensor.rig.X_BR()}) {
    pav::trainer::EyeImage a, b;
    renderer.render(full, X_WB * X_BC, a);
    renderer.render(culled, X_WB * X_BC, b);
    CHECK(a.grey == b.grey);
    CHECK(a.labels == b.labels);
    CHECK(std::equal(a.depth_m.begin(), a.depth_m.end(), b.depth_m.begin(), b.depth_m.end()));
  }
}

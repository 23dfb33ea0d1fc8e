// Sensors with their own clock, and the camera sensors end to end.
#include "trainer/session/camera_sensor.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/world/world.hpp"

namespace {

using pav::recordings::Scenario;

pav::vehicle::VehicleState still(const Eigen::Vector3d& p_W) {
  pav::vehicle::VehicleState s;
  s.p_WB = p_W;
  return s;
}

// One reading of a vehicle standing at 1 m height: valid, with a velocity for every point. Its spans point
// into `sensor`.
pav::trainer::SensorReading readWithVelocities(pav::trainer::Sensor& sensor) {
  const auto r = sensor.read(0, 0.0, still(Eigen::Vector3d(0, 0, 1.0)));
  REQUIRE(r.valid);
  REQUIRE(r.velocities_B.size() == r.points_B.size());
  return r;
}

// A figure 2 m ahead of a vehicle at 1 m height, walking toward it at 0.5 m/s.
Scenario figureAhead(pav::recordings::SensorSpec::Type type) {
  Scenario sc;
  sc.physics_hz = 1000;
  sc.control_hz = 100;
  sc.scene.ground = pav::recordings::SceneSpec::Ground::kPlain;
  pav::recordings::ObstacleSpec fig;
  fig.shape = pav::recordings::ObstacleSpec::Shape::kFigure;
  fig.center_W = Eigen::Vector3d(2.15, 0.0, 0.875);
  fig.size_m = Eigen::Vector3d(0.3, 0.5, 1.75);
  fig.velocity_W = Eigen::Vector3d(-0.5, 0.0, 0.0);
  fig.n_points = 0;
  sc.obstacles.push_back(fig);
  sc.sensor.type = type;
  sc.sensor.rate_hz = 20.0;
  sc.sensor.filter.pixel_stride = 2;
  return sc;
}

}  // namespace

TEST_CASE("timed sensor: captures at its rate, delivers after its latency, goes stale past max_age",
          "[functional]") {
  Scenario sc;
  pav::recordings::ObstacleSpec box;
  box.center_W = Eigen::Vector3d(3, 0, 1);
  sc.obstacles.push_back(box);
  sc.sensor.rate_hz = 20.0;
  sc.sensor.latency_s = 0.03;
  sc.sensor.max_age_s = 0.1;
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::TimedPointsSensor sensor(sc, world);
  const auto s = still(Eigen::Vector3d(0, 0, 1));
  // Control at 200 Hz: ticks of 5 ms.
  for (std::int64_t tick = 0; tick <= 200; tick += 5) {
    const auto r = sensor.read(tick, double(tick) / 1000.0, s);
    if (tick < 30) {
      REQUIRE_FALSE(r.valid);  // the first capture (t = 0) is not delivered before 30 ms
      continue;
    }
    REQUIRE(r.valid);
    // Newest delivered capture: the latest multiple of 50 ms at least 30 ms ago.
    const std::int64_t captured = ((tick - 30) / 50) * 50;
    CHECK(r.age_s == Approx(double(tick - captured) / 1000.0));
    CHECK(r.points_B.size() == 500);
  }
  CHECK(sensor.captures() == 5);  // 0, 50, 100, 150, 200 ms

  SECTION("a rate too low for max_age: no data between deliveries") {
    sc.sensor.rate_hz = 5.0;  // a capture every 200 ms, each valid for 100 ms
    pav::trainer::TimedPointsSensor slow(sc, world);
    int valid = 0, stale = 0;
    for (std::int64_t tick = 0; tick < 1000; tick += 5)
      (slow.read(tick, double(tick) / 1000.0, s).valid ? valid : stale)++;
    CHECK(valid > 0);
    CHECK(stale > valid);
  }
}

TEST_CASE("stereo sensor: a figure ahead is seen where it is, same inputs give the same cloud",
          "[functional]") {
  const Scenario sc = figureAhead(pav::recordings::SensorSpec::Type::kStereo);
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::StereoSensor a(sc, world), b(sc, world);
  const auto s = still(Eigen::Vector3d(0, 0, 1.0));
  const auto ra = a.read(0, 0.0, s);
  const auto rb = b.read(0, 0.0, s);
  REQUIRE(ra.valid);
  REQUIRE(ra.points_B.size() > 50);
  REQUIRE(ra.points_B.size() == rb.points_B.size());
  CHECK(std::equal(ra.points_B.begin(), ra.points_B.end(), rb.points_B.begin()));
  CHECK(ra.velocities_B.empty());  // static world unless true_velocities
  // The figure's front is 2.0 m ahead of the vehicle; the camera is 0.1 m forward of the body origin.
  std::size_t on_figure = 0;
  for (const auto& p : ra.points_B) on_figure += p.x() > 1.85f && p.x() < 2.35f && std::abs(p.y()) < 0.35f;
  CHECK(double(on_figure) / double(ra.points_B.size()) > 0.9);
}

TEST_CASE("ground-truth velocities from the object-id pass follow the figure", "[functional]") {
  for (auto type : {pav::recordings::SensorSpec::Type::kStereo, pav::recordings::SensorSpec::Type::kDepth}) {
    Scenario sc = figureAhead(type);
    sc.sensor.true_velocities = true;
    const auto world = pav::trainer::buildWorld(sc);
    const auto sensor = pav::trainer::makeSensor(sc, world);
    const auto r = readWithVelocities(*sensor);
    // Points where the figure is move with it; the ground (seen by the depth camera) stands still.
    std::size_t on_figure = 0, moving = 0, ground = 0, ground_still = 0;
    for (std::size_t i = 0; i < r.points_B.size(); ++i) {
      const auto& p = r.points_B[i];
      const bool still_v = r.velocities_B[i].isZero(0.0f);
      if (p.x() > 1.85f && p.x() < 2.35f && std::abs(p.y()) < 0.35f && p.z() > -0.9f) {
        ++on_figure;
        moving += r.velocities_B[i].isApprox(Eigen::Vector3f(-0.5f, 0, 0));
      } else if (p.z() < -0.95f && p.x() > 2.6f) {
        ++ground;
        ground_still += still_v;
      }
    }
    INFO(pav::recordings::sensorTypeName(type) << ": " << moving << " of " << on_figure << " moving");
    REQUIRE(on_figure > 50);
    CHECK(double(moving) / double(on_figure) > 0.9);  // stereo: block edges mix labels in a few voxels
    CHECK(ground_still == ground);
  }
}

TEST_CASE("depth sensor: seeded noise and dropout are repeatable and thin the cloud", "[functional]") {
  Scenario sc = figureAhead(pav::recordings::SensorSpec::Type::kDepth);
  sc.sensor.filter.voxel_leaf_m = 0.0;
  const auto world = pav::trainer::buildWorld(sc);
  const auto s = still(Eigen::Vector3d(0, 0, 1.0));
  pav::trainer::DepthSensor ideal(sc, world);
  const std::size_t n_ideal = ideal.read(0, 0.0, s).points_B.size();
  sc.sensor.dropout = 0.5;
  sc.sensor.noise_sigma_m = 0.01;
  pav::trainer::DepthSensor a(sc, world), b(sc, world);
  const auto ra = a.read(0, 0.0, s), rb = b.read(0, 0.0, s);
  REQUIRE(ra.points_B.size() == rb.points_B.size());
  CHECK(std::equal(ra.points_B.begin(), ra.points_B.end(), rb.points_B.begin()));
  CHECK(double(ra.points_B.size()) == Approx(0.5 * double(n_ideal)).epsilon(0.05));
}

TEST_CASE("experiment: a figure walking at a stationary sensor pushes along -z optical", "[functional]") {
  auto sc =
      pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/experiment-forward-backward.json");
  sc.duration_s = 8.0;                                         // the approach
  sc.sensor.type = pav::recordings::SensorSpec::Type::kDepth;  // fast; the stereo run is the CLI's
  const auto world = pav::trainer::buildWorld(sc);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  const auto session = pav::trainer::runOpticalAxes(sc, world, *sensor);
  const auto st = pav::trainer::opticalAxesStats(session);
  REQUIRE(st.frames_in_soi > 0);
  CHECK(st.axis[2].f_max < 0.0);              // F_z < 0 whenever the figure is in the SOI
  CHECK(st.axis[2].dominant_share > 0.9);     // and it is the largest input
  CHECK(std::abs(st.axis[0].u_mean) < 0.05);  // roll ~ 0: the figure walks on the axis
  // Optical and body agree: F_C = R_CB F_B, u_z is the pitch input.
  for (const auto& f : session.frames) {
    REQUIRE(f.F_rep_C);
    REQUIRE(f.F_rep_C->z() == Approx(f.F_rep_B.x()).margin(1e-12));
    REQUIRE(f.control_C->z() == Approx(f.avoidance.pitch_rad).margin(1e-12));
    REQUIRE(f.control_C->x() == Approx(f.avoidance.roll_rad).margin(1e-12));
  }
}

TEST_CASE("image noise: Gaussian of the given sigma, seeded, the eyes' noise unrelated at every disparity",
          "[unit]") {
  const int w = 752, h = 480;
  const std::vector<std::uint8_t> grey(static_cast<std::size_t>(w * h), 128);
  const std::size_t pixels = static_cast<std::size_t>(w * h);
  pav::trainer::ImageNoise noise(2.0, 42, pixels), same(2.0, 42, pixels);
  std::vector<std::uint8_t> l = grey, r = grey, l2 = grey, r2 = grey;
  noise.apply(l, r);
  same.apply(l2, r2);
  CHECK(l == l2);  // same seed, same bytes
  CHECK(r == r2);
  double sum = 0.0, sq = 0.0;
  for (auto v : l) {
    sum += v - 128.0;
    sq += (v - 128.0) * (v - 128.0);
  }
  const double n = double(l.size()), mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  CHECK(std::abs(mean) < 0.02);
  CHECK(sd == Approx(2.0).epsilon(0.03));  // rounding to whole grey levels adds 1/12 to the variance
  // Left against right shifted by every disparity the matcher could find: no correlation.
  double worst = 0.0;
  for (int d = 0; d < 64; ++d) {
    double c = 0.0;
    std::size_t k = 0;
    for (int v = 0; v < h; v += 4) {
      for (int u = d; u < w; ++u, ++k) {
        c += (l[std::size_t(v * w + u)] - 128.0) * (r[std::size_t(v * w + u - d)] - 128.0);
      }
    }
    worst = std::max(worst, std::abs(c / double(k)) / (sd * sd));
  }
  CHECK(worst < 0.02);
  // The next capture draws other noise; sigma 0 is the ideal camera.
  std::vector<std::uint8_t> l3 = grey, r3 = grey;
  noise.apply(l3, r3);
  CHECK(l3 != l);
  pav::trainer::ImageNoise off(0.0, 42, pixels);
  std::vector<std::uint8_t> l4 = grey, r4 = grey;
  off.apply(l4, r4);
  CHECK(l4 == grey);
  CHECK(r4 == grey);
  // A camera larger than the default table gets a table of its own size: noise on every pixel.
  const std::vector<std::uint8_t> big(1280u * 1024u, 128);
  pav::trainer::ImageNoise large(2.0, 7, big.size());
  std::vector<std::uint8_t> bl = big, br = big;
  large.apply(bl, br);
  std::size_t touched = 0;
  for (std::size_t i = 0; i < bl.size(); ++i) touched += bl[i] != 128;
  CHECK(touched > big.size() / 2);  // |noise| >= 0.5 grey levels: about 80 % of the pixels at sigma 2
}

TEST_CASE("stereo with image noise: the figure is still seen, a plain wall still is not", "[functional]") {
  Scenario sc = figureAhead(pav::recordings::SensorSpec::Type::kStereo);
  sc.sensor.image_noise_sigma = 2.0;
  const auto world = pav::trainer::buildWorld(sc);
  pav::trainer::StereoSensor sensor(sc, world);
  const auto r = sensor.read(0, 0.0, still(Eigen::Vector3d(0, 0, 1.0)));
  REQUIRE(r.valid);
  std::size_t on_figure = 0;
  for (const auto& p : r.points_B) on_figure += p.x() > 1.85f && p.x() < 2.35f && std::abs(p.y()) < 0.35f;
  INFO(r.points_B.size() << " points, " << on_figure << " on the figure");
  CHECK(on_figure > 50);
  CHECK(double(on_figure) / double(r.points_B.size()) > 0.8);

  // A plain wall 3 m ahead fills the view: noise alone gives block matching little to lock on to.
  Scenario wall = sc;
  wall.obstacles.front().shape = pav::recordings::ObstacleSpec::Shape::kBox;
  wall.obstacles.front().velocity_W.setZero();
  wall.obstacles.front().center_W = Eigen::Vector3d(3.6, 0.0, 1.0);
  wall.obstacles.front().size_m = Eigen::Vector3d(1.0, 30.0, 30.0);
  const auto textured_count = [&](bool textured) {
    Scenario s = wall;
    s.obstacles.front().textured = textured;
    const auto wworld = pav::trainer::buildWorld(s);
    pav::trainer::StereoSensor cam(s, wworld);
    cam.read(0, 0.0, still(Eigen::Vector3d(0, 0, 1.0)));
    return cam.lastCapture().n_reprojected;
  };
  const std::size_t textured = textured_count(true), plain = textured_count(false);
  INFO("textured " << textured << ", plain " << plain);
  CHECK(plain * 10 < textured);
}

TEST_CASE("motion compensation: a delayed cloud moved into the body frame of now matches a fresh one",
          "[functional]") {
  // The vehicle flies +x at 2 m/s and yaws at 0.5 rad/s; the points sensor behind 100 ms of latency. The
  // oracle: the untimed points sensor at the reading's state, which sees the world as it is now.
  Scenario sc;
  pav::recordings::ObstacleSpec box;
  box.center_W = Eigen::Vector3d(4, 1, 1);
  box.n_points = 200;
  sc.obstacles.push_back(box);
  sc.sensor.rate_hz = 20.0;
  sc.sensor.latency_s = 0.1;
  sc.sensor.max_age_s = 0.5;
  const auto world = pav::trainer::buildWorld(sc);
  const auto stateAt = [](double t) {
    pav::vehicle::VehicleState s;
    s.p_WB = Eigen::Vector3d(2.0 * t, 0.0, 1.0);
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d::UnitZ()));
    s.v_WB_W = Eigen::Vector3d(2.0, 0.0, 0.0);
    return s;
  };
  for (const bool compensate : {false, true}) {
    sc.sensor.motion_compensation = compensate;
    pav::trainer::TimedPointsSensor timed(sc, world);
    pav::trainer::PointsSensor fresh(world);
    double worst = 0.0;
    int compared = 0;
    for (std::int64_t tick = 0; tick <= 400; tick += 5) {
      const double t = double(tick) / 1000.0;
      const auto s = stateAt(t);
      const auto r = timed.read(tick, t, s);
      if (!r.valid || r.age_s == 0.0) continue;
      const auto truth = fresh.read(tick, t, s);
      REQUIRE(r.points_B.size() == truth.points_B.size());
      for (std::size_t i = 0; i < r.points_B.size(); ++i) {
        worst = std::max(worst, double((r.points_B[i] - truth.points_B[i]).norm()));
      }
      ++compared;
    }
    INFO((compensate ? "compensated" : "as captured")
         << ": worst " << worst << " m over " << compared << " readings");
    REQUIRE(compared > 40);
    if (compensate)
      CHECK(worst < 1e-4);
    else
      CHECK(worst > 0.2);  // at least the 0.2 m flown during the latency, plus the turn
  }
}

namespace {

// 300 obstacles: 299 static boxes (a wall behind the mover, the rest a block of houses out of view behind the
// vehicle) and, at index 260, a box moving across the view. With 8-bit labels clamped at 254, the mover
// shared its label with the boxes after it and took their velocity, zero.
Scenario threeHundred(pav::recordings::SensorSpec::Type type) {
  Scenario sc;
  sc.physics_hz = 1000;
  sc.control_hz = 100;
  sc.scene.ground = pav::recordings::SceneSpec::Ground::kPlain;
  sc.sensor.type = type;
  sc.sensor.rate_hz = 20.0;
  sc.sensor.true_velocities = true;
  sc.sensor.filter.pixel_stride = 2;
  sc.sensor.filter.voxel_leaf_m = 0.0;  // every pixel's own point and velocity
  for (int i = 0; i < 300; ++i) {
    pav::recordings::ObstacleSpec house;
    house.id = i + 1;
    house.n_points = 0;
    house.size_m = Eigen::Vector3d(2, 2, 3);
    house.center_W = Eigen::Vector3d(-20.0 - 4.0 * (i / 20), -40.0 + 4.0 * (i % 20), 1.5);
    sc.obstacles.push_back(house);
  }
  pav::recordings::ObstacleSpec wall;
  wall.id = 1000;
  wall.n_points = 0;
  wall.center_W = Eigen::Vector3d(8.5, 0, 3);
  wall.size_m = Eigen::Vector3d(1, 30, 6);
  sc.obstacles.back() = wall;  // the last object: in view, behind the mover
  pav::recordings::ObstacleSpec mover;
  mover.id = 261;
  mover.n_points = 0;
  mover.center_W = Eigen::Vector3d(4, 0, 1);
  mover.size_m = Eigen::Vector3d(1, 1.5, 1.5);
  mover.velocity_W = Eigen::Vector3d(0, 0.5, 0);
  sc.obstacles[260] = mover;
  return sc;
}

}  // namespace

TEST_CASE("300 objects: the mover's points carry its true velocity, the wall behind it stands still",
          "[functional]") {
  for (auto type : {pav::recordings::SensorSpec::Type::kDepth, pav::recordings::SensorSpec::Type::kStereo}) {
    const Scenario sc = threeHundred(type);
    const auto world = pav::trainer::buildWorld(sc);
    REQUIRE(world.objects.size() == 300);
    REQUIRE(world.objects[260].moving());
    const auto sensor = pav::trainer::makeSensor(sc, world);
    const auto r = readWithVelocities(*sensor);
    std::size_t on_mover = 0, moving = 0, on_wall = 0, wall_still = 0;
    for (std::size_t i = 0; i < r.points_B.size(); ++i) {
      const auto& p = r.points_B[i];
      // The mover's front face is 3.5 m ahead, the wall's 8 m.
      if (std::abs(p.x() - 3.5f) < 0.2f && std::abs(p.y()) < 0.6f && std::abs(p.z()) < 0.6f) {
        ++on_mover;
        moving += r.velocities_B[i].isApprox(Eigen::Vector3f(0, 0.5f, 0));
      } else if (std::abs(p.x() - 8.0f) < 0.2f) {
        ++on_wall;
        wall_still += r.velocities_B[i].isZero(0.0f);
      }
    }
    INFO(pav::recordings::sensorTypeName(type)
         << ": " << moving << " of " << on_mover << " on the mover moving, " << wall_still << " of "
         << on_wall << " on the wall still");
    REQUIRE(on_mover > 50);
    REQUIRE(on_wall > 50);
    CHECK(double(moving) / double(on_mover) > 0.95);
    // Stereo fattens the mover by half a block onto the wall, which then takes the mover's velocity.
    CHECK(double(wall_still) / double(on_wall) > 0.9);
  }
}

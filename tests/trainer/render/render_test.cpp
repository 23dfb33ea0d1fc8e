// The renderer against geometry known in closed form.
#include "trainer/render/gl/render.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

namespace {

using pav::trainer::EyeImage;
using pav::trainer::RenderBox;
using pav::trainer::Renderer;
using pav::trainer::RenderScene;

// A camera at the origin looking along world +x, level (optical z = world x, optical x = world -y).
Eigen::Isometry3d lookingAlongX(const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = pav::avoidance::R_BC_forward();
  X.translation() = p_W;
  return X;
}

RenderScene wallAt(double x, bool textured) {
  RenderScene scene;
  scene.ground = pav::trainer::GroundStyle::kNone;
  RenderBox wall;
  wall.center_W = Eigen::Vector3d(x + 0.5, 0.0, 0.0);
  wall.size_m = Eigen::Vector3d(1.0, 40.0, 40.0);
  wall.label = 7;
  wall.textured = textured;
  scene.boxes.push_back(wall);
  return scene;
}

}  // namespace

TEST_CASE("render: depth of a wall 3 m ahead is 3 m at every pixel, labels name it", "[functional]") {
  pav::avoidance::PinholeCamera cam;  // 752 x 480, 98 deg
  Renderer r(cam);
  EyeImage img;
  r.render(wallAt(3.0, true), lookingAlongX(Eigen::Vector3d::Zero()), img);
  REQUIRE(img.width == 752);
  REQUIRE(img.depth_m.size() == 752u * 480u);
  double worst = 0.0;
  for (float z : img.depth_m) worst = std::max(worst, std::abs(double(z) - 3.0));
  CHECK(worst < 1e-3);
  CHECK(std::all_of(img.labels.begin(), img.labels.end(), [](std::uint16_t l) { return l == 7; }));
}

TEST_CASE("render: the pinhole model holds: a box edge lands on the predicted column", "[functional]") {
  pav::avoidance::PinholeCamera cam;
  Renderer r(cam);
  RenderScene scene;
  scene.ground = pav::trainer::GroundStyle::kNone;
  RenderBox
      b;  // a thin board, its left edge (world +y) 0.5 m right of the axis at 4 m depth: optical x = +0.5
  b.center_W = Eigen::Vector3d(4.005, -2.5, 0.0);
  b.size_m = Eigen::Vector3d(0.01, 4.0, 4.0);
  b.label = 3;
  scene.boxes.push_back(b);
  EyeImage img;
  r.render(scene, lookingAlongX(Eigen::Vector3d::Zero()), img);
  const double u_edge = cam.cx() + cam.fx() * 0.5 / 4.01;  // the board's back edge, the one seen first
  const int row = 240;
  int first = -1;
  for (int u = 0; u < img.width; ++u) {
    if (img.labels[static_cast<std::size_t>(row * img.width + u)] == 3) {
      first = u;
      break;
    }
  }
  CHECK(std::abs(first - u_edge) <= 1.0);
  // Sky above the box's top (2 m at 4 m depth is row cy - fx / 2 ... beyond the image): sky only at the left.
  CHECK(img.labels[static_cast<std::size_t>(row * img.width)] == pav::trainer::kSkyLabel);
  CHECK(std::isinf(img.depth_m[static_cast<std::size_t>(row * img.width)]));
}

TEST_CASE("render: same scene, same pose, same bytes", "[functional]") {
  pav::avoidance::PinholeCamera cam;
  Renderer r(cam);
  EyeImage a, b;
  const auto scene = wallAt(2.0, true);
  r.render(scene, lookingAlongX(Eigen::Vector3d(0, 0.1, 0.2)), a);
  r.render(wallAt(5.0, false), lookingAlongX(Eigen::Vector3d::Zero()), b);  // something else in between
  r.render(scene, lookingAlongX(Eigen::Vector3d(0, 0.1, 0.2)), b);
  CHECK(a.grey == b.grey);
  CHECK(a.depth_m == b.depth_m);
  CHECK(a.labels == b.labels);
}

TEST_CASE("render: textured facades carry texture, plain ones are uniform", "[functional]") {
  pav::avoidance::PinholeCamera cam;
  Renderer r(cam);
  const auto spread = [&](bool textured) {
    EyeImage img;
    r.render(wallAt(3.0, textured), lookingAlongX(Eigen::Vector3d::Zero()), img);
    const auto [lo, hi] = std::minmax_element(img.grey.begin(), img.grey.end());
    return int(*hi) - int(*lo);
  };
  CHECK(spread(true) > 100);
  CHECK(spread(false) == 0);
}

TEST_CASE("render: every face of a box is seen from outside, none from behind (back faces culled)",
          "[functional]") {
  pav::avoidance::PinholeCamera cam;
  cam.width_px = 64;
  cam.height_px = 48;
  Renderer r(cam);
  RenderScene scene;
  scene.ground = pav::trainer::GroundStyle::kNone;
  RenderBox b;
  b.center_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  b.size_m = Eigen::Vector3d(1.0, 2.0, 4.0);
  b.label = 9;
  scene.boxes.push_back(b);
  // From 5 m outside each face, looking at the box's centre: the face is at 5 m on the optical axis.
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = side;
      const Eigen::Vector3d eye = b.center_W + n * (0.5 * b.size_m[axis] + 5.0);
      // Optical frame: z along -n, x and y any right-handed completion.
      const Eigen::Vector3d z = -n, helper = axis == 2 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d x = helper.cross(z).normalized(), y = z.cross(x);
      EyeImage img;
      r.render(scene, pav::trainer::opticalFrame(x, y, z, eye), img);
      const std::size_t centre =
          static_cast<std::size_t>((cam.height_px / 2) * cam.width_px + cam.width_px / 2);
      INFO("face " << (side > 0 ? "+" : "-") << "xyz"[axis]);
      CHECK(img.labels[centre] == 9);
      CHECK(img.depth_m[centre] == Approx(5.0).margin(1e-3));
      // From inside the box, looking at the same face from behind: culled, so the sky.
      const Eigen::Vector3d x_in = helper.cross(n).normalized();
      r.render(scene, pav::trainer::opticalFrame(x_in, n.cross(x_in), n, b.center_W), img);
      CHECK(img.labels[centre] == pav::trainer::kSkyLabel);
    }
  }
}

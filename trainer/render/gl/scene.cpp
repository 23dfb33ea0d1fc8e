#include "trainer/render/gl/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pav::trainer {
namespace {

RenderScene emptyScene(const recordings::Scenario& sc) {
  RenderScene scene;
  switch (sc.scene.ground) {
    case recordings::SceneSpec::Ground::kTextured:
      scene.ground = GroundStyle::kTextured;
      break;
    case recordings::SceneSpec::Ground::kPlain:
      scene.ground = GroundStyle::kPlain;
      break;
    case recordings::SceneSpec::Ground::kNone:
      scene.ground = GroundStyle::kNone;
      break;
  }
  scene.sky_grey = sc.scene.sky_grey;
  return scene;
}

void addObject(RenderScene& scene, const World& world, std::size_t k, double t) {
  const WorldObject& obj = world.objects[k];
  const Eigen::Vector3d c = poseAt(world, k, t).p_W;
  if (obj.prism >= 0) {  // a building over a footprint (static): drawn as its prism
    RenderBox b;
    b.center_W = c;
    b.size_m = obj.size_m;
    b.label = obj.label;
    b.textured = obj.look.textured;
    b.albedo = obj.look.albedo;
    b.texture_origin_W = c;
    b.texture_offset = obj.look.texture_offset;
    b.facade = true;
    b.footprint = &world.prisms[static_cast<std::size_t>(obj.prism)].footprint_W;
    scene.boxes.push_back(b);
    return;
  }
  for (const auto& part : obj.parts) {
    RenderBox b;
    b.center_W = c + part.offset_m;
    b.size_m = part.size_m;
    b.label = obj.label;
    b.textured = obj.look.textured;
    b.albedo = obj.look.albedo;
    b.texture_origin_W = c;  // the texture rides on the obstacle
    b.texture_offset = obj.look.texture_offset;
    b.facade = obj.face_spacing_m > 0.0;  // the city's buildings
    scene.boxes.push_back(b);
  }
}

}  // namespace

RenderOptions renderOptions(const recordings::Scenario& sc) {
  RenderOptions o;
  o.near_m = sc.sensor.near_m;
  o.far_m = sc.sensor.far_m;
  o.texture_tile_m = sc.scene.texture_tile_m;
  o.texture_seed = sc.seed;
  return o;
}

RenderScene sceneAt(const recordings::Scenario& sc, const World& world, double t) {
  RenderScene scene = emptyScene(sc);
  for (std::size_t k = 0; k < world.objects.size(); ++k) addObject(scene, world, k, t);
  return scene;
}

RenderScene sceneAt(const recordings::Scenario& sc, const World& world, double t, const Eigen::Vector3d& p_W,
                    double radius_m) {
  RenderScene scene = emptyScene(sc);
  // The static objects in range and every moving one, merged in the world's order: the draw order, and so the
  // winner of a depth tie, stays what it is without culling.
  std::vector<std::uint32_t> near;
  world.grid.within(p_W, radius_m, near);
  std::size_t next_moving = 0;  // moving_boxes are grouped by object, in the world's order
  const auto moving_before = [&](std::size_t limit) {
    while (next_moving < world.moving_boxes.size() && world.moving_boxes[next_moving].object < limit) {
      const std::size_t k = world.moving_boxes[next_moving].object;
      addObject(scene, world, k, t);
      next_moving += std::max<std::size_t>(world.objects[k].boxes.count, 1);
    }
  };
  for (const std::uint32_t k : near) {
    moving_before(k);
    addObject(scene, world, k, t);
  }
  moving_before(world.objects.size());
  return scene;
}

double viewRadius(const recordings::SensorSpec& sensor) {
  const auto& cam = sensor.rig.camera;
  // The frustum's corner rays (render.cpp's glFrustum) reach farthest at the far plane.
  const double fx = cam.fx();
  const double kx = std::max(cam.cx() + 0.5, cam.width_px - cam.cx() - 0.5) / fx;
  const double ky = std::max(cam.cy() + 0.5, cam.height_px - cam.cy() - 0.5) / fx;
  const double eye_m =
      std::max(sensor.rig.X_BL().translation().norm(), sensor.rig.X_BR().translation().norm());
  return 1.01 * (sensor.far_m * std::sqrt(1.0 + kx * kx + ky * ky) + eye_m);  // 1 % against rounding
}

}  // namespace pav::trainer

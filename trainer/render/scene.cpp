#include "trainer/render/scene.hpp"

namespace pav::trainer {

RenderOptions renderOptions(const recordings::Scenario& sc) {
  RenderOptions o;
  o.near_m = sc.sensor.near_m;
  o.far_m = sc.sensor.far_m;
  o.texture_tile_m = sc.scene.texture_tile_m;
  o.texture_seed = sc.seed;
  return o;
}

RenderScene sceneAt(const recordings::Scenario& sc, const World& world, double t) {
  RenderScene scene;
  switch (sc.scene.ground) {
    case recordings::SceneSpec::Ground::kTextured: scene.ground = GroundStyle::kTextured; break;
    case recordings::SceneSpec::Ground::kPlain: scene.ground = GroundStyle::kPlain; break;
    case recordings::SceneSpec::Ground::kNone: scene.ground = GroundStyle::kNone; break;
  }
  scene.sky_grey = sc.scene.sky_grey;
  for (const auto& obj : world.objects) {
    const Eigen::Vector3d c = centerAt(*obj.spec, t);
    for (const auto& part : obj.parts) {
      RenderBox b;
      b.center_W = c + part.offset_m;
      b.size_m = part.size_m;
      b.label = obj.label;
      b.textured = obj.spec->textured;
      b.albedo = obj.spec->albedo;
      b.texture_origin_W = c;  // the texture rides on the obstacle
      b.texture_offset = obj.texture_offset;
      scene.boxes.push_back(b);
    }
  }
  return scene;
}

}  // namespace pav::trainer

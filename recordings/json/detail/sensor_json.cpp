#include "recordings/json/detail/sensor_json.hpp"

#include <cmath>

#include "recordings/json/detail/params_json.hpp"

namespace pav::recordings::detail {
namespace {

template <class E>
E pick(ObjectReader& r, const char* key, E current, std::initializer_list<std::pair<const char*, E>> names) {
  if (!r.has(key)) return current;
  std::string s;
  r.string(key, s);
  std::string all;
  for (const auto& [name, value] : names) {
    if (s == name) return value;
    all += (all.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  r.fail(key, s, "must be one of " + all);
}

}  // namespace

void readSensor(ObjectReader& r, SensorSpec& s) {
  using T = SensorSpec::Type;
  s.type = pick(r, "type", s.type, {{"points", T::kPoints}, {"stereo", T::kStereo}, {"depth", T::kDepth}});
  r.number("rate_hz", s.rate_hz, ">=0");
  r.number("latency_s", s.latency_s, ">=0");
  r.number("max_age_s", s.max_age_s, ">0");
  if (r.has("camera")) {
    auto c = r.child("camera");
    c.integer("width", s.rig.camera.width_px, 16, 8192);
    c.integer("height", s.rig.camera.height_px, 16, 8192);
    c.number("fov_h_deg", s.rig.camera.fov_h_deg, ">0");
    if (s.rig.camera.fov_h_deg >= 170.0)
      c.fail("fov_h_deg", s.rig.camera.fov_h_deg, "must be below 170 deg (pinhole)");
    c.number("baseline", s.rig.baseline_m, ">0");
    c.vec3("position", s.rig.p_BL_B);
    c.vec3("rpy_deg", s.rig.rpy_deg);
    c.number("near", s.near_m, ">0");
    c.number("far", s.far_m, ">0");
    c.finish();
  }
  if (r.has("matcher")) {
    auto m = r.child("matcher");
    using M = avoidance::MatcherType;
    auto& p = s.matcher;
    p.type = pick(m, "type", p.type, {{"bm", M::kBlockMatching}, {"sgbm", M::kSemiGlobal}});
    m.integer("num_disparities", p.num_disparities, 16, 512);
    m.integer("min_disparity", p.min_disparity, 0, 256);
    m.integer("block_size", p.block_size, 1, 255);
    m.integer("prefilter_cap", p.prefilter_cap, 1, 63);
    m.integer("texture_threshold", p.texture_threshold, 0, 100000);
    m.integer("uniqueness_ratio", p.uniqueness_ratio, 0, 100);
    m.integer("speckle_window_size", p.speckle_window_size, 0, 100000);
    m.integer("speckle_range", p.speckle_range, 0, 1000);
    m.integer("disp12_max_diff", p.disp12_max_diff, -1, 1000);
    m.integer("p1", p.p1, 0, 1000000);
    m.integer("p2", p.p2, 0, 1000000);
    m.finish();
    validated(m.file(), "sensor.", [&] { avoidance::validate(p); });
  }
  if (r.has("range")) {
    const auto& v = r.at("range");
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      r.fail("range", v, "must be [min, max] depth in metres");
    }
    s.filter.min_depth_m = v[0].get<double>();
    s.filter.max_depth_m = v[1].get<double>();
  }
  r.number("voxel_leaf", s.filter.voxel_leaf_m, ">=0");
  r.integer("pixel_stride", s.filter.pixel_stride, 1, 16);
  validated(r.file(), "sensor.", [&] { avoidance::validate(s.filter); });
  if (r.has("depth_noise")) {
    auto n = r.child("depth_noise");
    n.number("sigma", s.noise_sigma_m, ">=0");
    n.number("sigma_quadratic", s.noise_quadratic_per_m, ">=0");
    n.number("dropout", s.dropout, ">=0");
    if (s.dropout > 1.0) n.fail("dropout", s.dropout, "must be a fraction in [0, 1]");
    n.finish();
  }
  r.boolean("true_velocities", s.true_velocities);
  r.boolean("motion_compensation", s.motion_compensation);
  if (r.has("image_noise")) {
    auto n = r.child("image_noise");
    n.number("sigma", s.image_noise_sigma, ">=0");
    if (s.image_noise_sigma > 64.0) n.fail("sigma", s.image_noise_sigma, "must be at most 64 grey levels");
    n.finish();
  }
}

nlohmann::json sensorJson(const SensorSpec& s) {
  const auto& m = s.matcher;
  return {
      {"type", sensorTypeName(s.type)},
      {"rate_hz", s.rate_hz},
      {"latency_s", s.latency_s},
      {"max_age_s", s.max_age_s},
      {"camera",
       {{"width", s.rig.camera.width_px},
        {"height", s.rig.camera.height_px},
        {"fov_h_deg", s.rig.camera.fov_h_deg},
        {"baseline", s.rig.baseline_m},
        {"position", vec3Json(s.rig.p_BL_B)},
        {"rpy_deg", vec3Json(s.rig.rpy_deg)},
        {"near", s.near_m},
        {"far", s.far_m}}},
      {"matcher",
       {{"type", m.type == avoidance::MatcherType::kBlockMatching ? "bm" : "sgbm"},
        {"num_disparities", m.num_disparities},
        {"min_disparity", m.min_disparity},
        {"block_size", m.block_size},
        {"prefilter_cap", m.prefilter_cap},
        {"texture_threshold", m.texture_threshold},
        {"uniqueness_ratio", m.uniqueness_ratio},
        {"speckle_window_size", m.speckle_window_size},
        {"speckle_range", m.speckle_range},
        {"disp12_max_diff", m.disp12_max_diff},
        {"p1", m.p1},
        {"p2", m.p2}}},
      {"range", {s.filter.min_depth_m, s.filter.max_depth_m}},
      {"voxel_leaf", s.filter.voxel_leaf_m},
      {"pixel_stride", s.filter.pixel_stride},
      {"depth_noise",
       {{"sigma", s.noise_sigma_m}, {"sigma_quadratic", s.noise_quadratic_per_m}, {"dropout", s.dropout}}},
      {"true_velocities", s.true_velocities},
      {"image_noise", {{"sigma", s.image_noise_sigma}}},
      {"motion_compensation", s.motion_compensation}};
}

void readScene(ObjectReader& r, SceneSpec& s) {
  using G = SceneSpec::Ground;
  s.ground =
      pick(r, "ground", s.ground, {{"textured", G::kTextured}, {"plain", G::kPlain}, {"none", G::kNone}});
  r.number("sky_grey", s.sky_grey, ">=0");
  if (s.sky_grey > 1.0) r.fail("sky_grey", s.sky_grey, "must be in [0, 1]");
  r.number("texture_tile", s.texture_tile_m, ">0");
}

nlohmann::json sceneJson(const SceneSpec& s) {
  const char* g = s.ground == SceneSpec::Ground::kTextured ? "textured"
                  : s.ground == SceneSpec::Ground::kPlain  ? "plain"
                                                           : "none";
  return {{"ground", g}, {"sky_grey", s.sky_grey}, {"texture_tile", s.texture_tile_m}};
}

void readObstacleLook(ObjectReader& r, ObstacleSpec& o) {
  using S = ObstacleSpec::Shape;
  o.shape = pick(r, "type", o.shape, {{"box", S::kBox}, {"figure", S::kFigure}});
  if (r.has("texture")) o.textured = pick(r, "texture", true, {{"textured", true}, {"plain", false}});
  r.number("albedo", o.albedo, ">=0");
  if (o.albedo > 1.0) r.fail("albedo", o.albedo, "must be in [0, 1]");
  r.vec3("velocity", o.velocity_W);
  if (r.has("waypoints")) {
    const auto& list = r.at("waypoints");
    if (!list.is_array()) r.fail("waypoints", list, "must be an array of {t, center} (empty: no path)");
    for (std::size_t i = 0; i < list.size(); ++i) {
      ObjectReader w(list[i], r.file(), r.fieldName("waypoints[" + std::to_string(i) + "]"));
      Waypoint p;
      if (!w.has("t") || !w.has("center")) w.fail("t", list[i], "a waypoint needs t and center");
      w.number("t", p.t_s);
      w.vec3("center", p.center_W);
      w.finish();
      o.waypoints.push_back(p);  // times increasing, a looped path closed: validate(Scenario)
    }
  }
  r.boolean("loop", o.loop);
}

void addObstacleLook(const ObstacleSpec& o, nlohmann::json& j) {
  j["type"] = o.shape == ObstacleSpec::Shape::kBox ? "box" : "figure";
  j["texture"] = o.textured ? "textured" : "plain";
  j["albedo"] = o.albedo;
  j["velocity"] = vec3Json(o.velocity_W);
  nlohmann::json w = nlohmann::json::array();
  for (const auto& p : o.waypoints) w.push_back({{"t", p.t_s}, {"center", vec3Json(p.center_W)}});
  j["waypoints"] = w;
  j["loop"] = o.loop;
}

}  // namespace pav::recordings::detail

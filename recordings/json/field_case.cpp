#include "recordings/json/field_case.hpp"

#include <cmath>

#include "recordings/json/detail/params_json.hpp"

namespace pav::recordings {

using detail::ObjectReader;
using nlohmann::json;

namespace {

std::vector<Eigen::Vector3d> readPoints(ObjectReader& r, const char* key) {
  std::vector<Eigen::Vector3d> out;
  if (!r.has(key)) return out;
  const json& list = r.at(key);
  if (!list.is_array()) r.fail(key, list, "must be an array of [x, y, z]");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& p = list[i];
    const std::string field = r.fieldName(key) + "[" + std::to_string(i) + "]";
    if (!p.is_array() || p.size() != 3)
      throw ConfigError(r.file(), field, detail::excerpt(p), "must be [x, y, z]");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) {
      if (!p[k].is_number() || !std::isfinite(p[k].get<double>())) {
        throw ConfigError(r.file(), field, detail::excerpt(p), "must hold 3 finite numbers");
      }
      v[k] = p[k].get<double>();
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

FieldCase loadFieldCase(const std::string& path) {
  const json j = detail::parseFile(path);
  ObjectReader r(j, path, "");
  FieldCase c;
  if (r.has("params")) {
    auto p = r.child("params");
    detail::readField(p, c.field, c.converter);
    p.finish();
  }
  r.vec3("vehicle_velocity", c.vehicle_velocity_B);
  c.points_B = readPoints(r, "points");
  c.point_velocities_B = readPoints(r, "point_velocities");
  r.finish();
  if (!c.point_velocities_B.empty() && c.point_velocities_B.size() != c.points_B.size()) {
    throw ConfigError(path, "point_velocities", std::to_string(c.point_velocities_B.size()) + " entries",
                      "must have one velocity per point (" + std::to_string(c.points_B.size()) + ")");
  }
  return c;
}

std::string fieldResultJson(const FieldResult& res) {
  json points = json::array();
  for (const auto& p : res.points) {
    const bool infinite = std::isinf(p.potential);
    points.push_back({{"potential", infinite ? json(nullptr) : json(p.potential)},
                      {"force", infinite ? json(nullptr) : detail::vec3Json(p.force_B)},
                      {"distance", p.finite_input ? json(p.r_m) : json(nullptr)},
                      {"v_vo", p.v_vo_mps},
                      {"in_fov", p.in_fov},
                      {"in_soi", p.in_set},
                      {"beyond_braking", p.beyond_braking}});
  }
  const json out = {
      {"points", points},
      {"n_points", res.cloud.n_points},
      {"n_in_soi", res.cloud.n_in_set},
      {"n_nonfinite", res.cloud.n_nonfinite},
      {"n_beyond_braking", res.cloud.n_beyond_braking},
      {"force_sum", detail::vec3Json(res.cloud.force_sum_B)},
      {"force_total", detail::vec3Json(res.cloud.force_total_B)},
      {"force_capped", detail::vec3Json(res.correction.force_capped_B)},
      {"control", json::array({res.correction.roll, res.correction.pitch, res.correction.thrust})}};
  return out.dump(2) + "\n";
}

}  // namespace pav::recordings

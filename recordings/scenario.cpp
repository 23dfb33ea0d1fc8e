#include "recordings/scenario.hpp"

#include "recordings/config_error.hpp"
#include "recordings/params_json.hpp"
#include "recordings/sensor_json.hpp"

namespace pav::recordings {

using detail::ObjectReader;

Scenario loadScenario(const std::string& path) { return detail::scenarioFromJson(detail::parseFile(path), path, ""); }

namespace detail {

Scenario scenarioFromJson(const nlohmann::json& j, const std::string& path, const std::string& prefix) {
  ObjectReader r(j, path, prefix);
  Scenario s;
  r.string("name", s.name);
  r.string("description", s.description);
  r.unsignedInteger("seed", s.seed);
  r.number("duration", s.duration_s, ">0");
  if (r.has("rates")) {
    auto rates = r.child("rates");
    rates.integer("physics_hz", s.physics_hz, 10, 100000);
    rates.integer("control_hz", s.control_hz, 1, 100000);
    rates.finish();
    if (s.physics_hz % s.control_hz != 0) {
      rates.fail("control_hz", s.control_hz, "must divide physics_hz (" + std::to_string(s.physics_hz) + ")");
    }
  }
  if (r.has("vehicle")) {
    auto v = r.child("vehicle");
    detail::readVehicle(v, s.vehicle);
    v.vec3("initial_position", s.initial_position_W);
    v.vec3("initial_velocity", s.initial_velocity_W);
    v.finish();
  }
  if (r.has("field")) {
    auto f = r.child("field");
    detail::readField(f, s.field, s.converter);
    f.finish();
  }
  r.boolean("assist", s.assist);
  if (r.has("obstacles")) {
    const auto& list = r.at("obstacles");
    if (!list.is_array()) r.fail("obstacles", list, "must be an array of boxes");
    for (std::size_t i = 0; i < list.size(); ++i) {
      ObjectReader o(list[i], path, r.fieldName("obstacles[" + std::to_string(i) + "]"));
      ObstacleSpec spec;
      spec.id = static_cast<int>(i) + 1;
      detail::readObstacleLook(o, spec);
      o.integer("id", spec.id, 1, 1000000);
      o.vec3("center", spec.center_W);
      o.vec3("size", spec.size_m, ">0");
      o.integer("points", spec.n_points, 0, 10000000);
      std::string sampling = "volume";
      o.string("sampling", sampling);
      if (sampling != "volume" && sampling != "surface") o.fail("sampling", sampling, "must be \"volume\" or \"surface\"");
      spec.sampling = sampling == "volume" ? ObstacleSpec::Sampling::kVolume : ObstacleSpec::Sampling::kSurface;
      o.finish();
      for (const auto& other : s.obstacles) {
        if (other.id == spec.id) o.fail("id", spec.id, "is used by another obstacle");
      }
      s.obstacles.push_back(spec);
    }
  }
  if (r.has("pilot")) {
    auto p = r.child("pilot");
    detail::readPilot(p, s.pilot);
    p.finish();
  }
  if (r.has("sensor")) {
    auto sensor = r.child("sensor");
    detail::readSensor(sensor, s.sensor);
    sensor.finish();
  }
  if (r.has("scene")) {
    auto scene = r.child("scene");
    detail::readScene(scene, s.scene);
    scene.finish();
  }
  r.finish();
  if (s.initial_position_W.z() <= s.vehicle.arm_radius_m) {
    r.fail("vehicle.initial_position", detail::vec3Json(s.initial_position_W), "must start above the ground");
  }
  return s;
}

}  // namespace detail

Scenario applyOverrides(const Scenario& scenario, const std::vector<std::string>& overrides) {
  nlohmann::json j = nlohmann::json::parse(scenarioJson(scenario));
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set", o, "", "must be key.path=value, e.g. field.mu=30");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
    if (value.is_discarded()) value = text;  // a bare word is a string
    nlohmann::json* node = &j;
    std::size_t start = 0;
    while (true) {
      const auto dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (part.empty() || !node->is_object()) throw ConfigError("--set", key, text, "is not a scenario key");
      if (dot == std::string::npos) {
        (*node)[part] = value;  // an unknown key is caught by the strict parser below
        break;
      }
      if (!node->contains(part)) throw ConfigError("--set", key, text, "names no section '" + part + "' of the scenario");
      node = &(*node)[part];
      start = dot + 1;
    }
  }
  return detail::scenarioFromJson(j, "--set", "");

}

std::string sensorTypeName(SensorSpec::Type type) {
  switch (type) {
    case SensorSpec::Type::kStereo: return "stereo";
    case SensorSpec::Type::kDepth: return "depth";
    case SensorSpec::Type::kPoints: break;
  }
  return "points";
}

std::string scenarioJson(const Scenario& s) {
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& o : s.obstacles) {
    nlohmann::json j = {{"type", "box"},
                        {"id", o.id},
                        {"center", detail::vec3Json(o.center_W)},
                        {"size", detail::vec3Json(o.size_m)},
                        {"points", o.n_points},
                        {"sampling", o.sampling == ObstacleSpec::Sampling::kVolume ? "volume" : "surface"}};
    detail::addObstacleLook(o, j);
    obstacles.push_back(j);
  }
  nlohmann::json vehicle = detail::vehicleJson(s.vehicle);
  vehicle["initial_position"] = detail::vec3Json(s.initial_position_W);
  vehicle["initial_velocity"] = detail::vec3Json(s.initial_velocity_W);
  const nlohmann::json j = {{"name", s.name},
                            {"description", s.description},
                            {"seed", s.seed},
                            {"duration", s.duration_s},
                            {"rates", {{"physics_hz", s.physics_hz}, {"control_hz", s.control_hz}}},
                            {"vehicle", vehicle},
                            {"field", detail::fieldJson(s.field, s.converter)},
                            {"assist", s.assist},
                            {"obstacles", obstacles},
                            {"pilot", detail::pilotJson(s.pilot)},
                            {"sensor", detail::sensorJson(s.sensor)},
                            {"scene", detail::sceneJson(s.scene)}};
  return j.dump(2);
}

}  // namespace pav::recordings

#include "recordings/json/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/check.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/json/detail/json_read.hpp"
#include "recordings/json/detail/params_json.hpp"
#include "recordings/json/detail/sensor_json.hpp"
#include "recordings/json/detail/urban_json.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {

using detail::ObjectReader;

Scenario loadScenario(const std::string& path) {
  return detail::scenarioFromJson(detail::parseFile(path), path, "");
}

namespace {

using nlohmann::json;

// The one thrower (core/check.hpp), the value as its JSON text.
[[noreturn]] void bad(const std::string& field, const json& value, const std::string& rule) {
  core::rejectField(field, value.dump(), rule);
}

// Rules as ObjectReader::number spells them: "" any finite, ">0", ">=0".
void number(const std::string& field, double v, const char* rule) {
  if (detail::numberOk(v, rule)) return;
  const std::string r = rule;
  bad(field, std::isfinite(v) ? json(v) : json(std::to_string(v)),
      r == ">0"    ? "must be a finite number > 0"
      : r == ">=0" ? "must be a finite number >= 0"
                   : "must be a finite number");
}

void vec3(const std::string& field, const Eigen::Vector3d& v, const char* rule) {
  for (int i = 0; i < 3; ++i) number(field + "[" + std::to_string(i) + "]", v[i], rule);
}

void integer(const std::string& field, long long v, long long lo, long long hi) {
  if (v < lo || v > hi)
    bad(field, v, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

// A physical range [lo, hi] (unit in the message): finite but extreme values crash ODE, hang the sensor's
// capture schedule or overflow the tick arithmetic (llround), so each quantity that reaches them is bounded.
void inRange(const std::string& field, double v, double lo, double hi, const char* unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return;
  std::ostringstream rule;
  rule << "must be in [" << lo << ", " << hi << "] " << unit;
  bad(field, std::isfinite(v) ? json(v) : json(std::to_string(v)), rule.str());
}

void vec3InRange(const std::string& field, const Eigen::Vector3d& v, double lo, double hi, const char* unit) {
  for (int i = 0; i < 3; ++i) inRange(field + "[" + std::to_string(i) + "]", v[i], lo, hi, unit);
}

// Positions within 1000 km, speeds within 1 km/s: far beyond any scene, far below overflow in ODE.
constexpr double kMaxCoordinate_m = 1e6;
constexpr double kMaxSpeed_mps = 1e3;

void fraction(const std::string& field, double v) {
  if (!(std::isfinite(v) && v >= 0.0 && v <= 1.0))
    bad(field, std::isfinite(v) ? json(v) : json(std::to_string(v)), "must be in [0, 1]");
}

// A module's validate() says "name = value: rule"; here it gains the scenario's section.
template <class F>
void within(const std::string& prefix, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  }
}

void validateObstacle(const std::string& at, const ObstacleSpec& o) {
  integer(at + ".id", o.id, 1, 1000000);
  vec3InRange(at + ".center", o.center_W, -kMaxCoordinate_m, kMaxCoordinate_m, "m");
  vec3(at + ".size", o.size_m, ">0");
  vec3InRange(at + ".size", o.size_m, 0.0, kMaxCoordinate_m, "m");
  integer(at + ".points", o.n_points, 0, 10000000);
  fraction(at + ".albedo", o.albedo);
  vec3InRange(at + ".velocity", o.velocity_W, -kMaxSpeed_mps, kMaxSpeed_mps, "m/s");
  // One motion per obstacle: a constant velocity and a path together would leave which one moves it to the
  // code (a resolved scenario writes both keys, so the test is on their values).
  if (!o.velocity_W.isZero(0.0) && !o.waypoints.empty()) {
    bad(at + ".velocity", detail::vec3Json(o.velocity_W),
        "and waypoints are both given: an obstacle moves by a constant velocity or along waypoints, not both "
        "(velocity [0, 0, 0] with waypoints)");
  }
  for (std::size_t i = 0; i < o.waypoints.size(); ++i) {
    const std::string w = at + ".waypoints[" + std::to_string(i) + "]";
    inRange(w + ".t", o.waypoints[i].t_s, -1e6, 1e6, "s");
    vec3InRange(w + ".center", o.waypoints[i].center_W, -kMaxCoordinate_m, kMaxCoordinate_m, "m");
    if (i > 0 && o.waypoints[i].t_s <= o.waypoints[i - 1].t_s) {
      bad(w + ".t", o.waypoints[i].t_s, "must be later than the previous waypoint's");
    }
  }
  if (o.loop && o.waypoints.size() < 2) bad(at + ".loop", true, "needs at least two waypoints");
  // A looped path that does not end where it starts would jump: a teleport for the kinematic body in ODE.
  if (o.loop && (o.waypoints.back().center_W - o.waypoints.front().center_W).norm() > 1e-9) {
    bad(at + ".loop", true, "needs a closed path: the last waypoint's centre must be the first's");
  }
}

void validateSensor(const SensorSpec& s, int physics_hz) {
  number("sensor.rate_hz", s.rate_hz, ">=0");
  // 0 = every control tick; otherwise at most one capture per physics tick (a faster rate schedules every
  // capture at tick 0 and the capture loop never ends) and at least one per 1000 s (llround overflows below).
  if (s.rate_hz != 0.0) {
    inRange("sensor.rate_hz", s.rate_hz, 1e-3, static_cast<double>(physics_hz),
            "Hz (0 = every control tick; at most rates.physics_hz)");
  }
  inRange("sensor.latency_s", s.latency_s, 0.0, 60.0, "s");
  number("sensor.max_age_s", s.max_age_s, ">0");
  inRange("sensor.max_age_s", s.max_age_s, 0.0, 3600.0, "s");
  const auto& c = s.rig.camera;
  integer("sensor.camera.width", c.width_px, 16, 8192);
  integer("sensor.camera.height", c.height_px, 16, 8192);
  number("sensor.camera.fov_h_deg", c.fov_h_deg, ">0");
  if (c.fov_h_deg >= 170.0) bad("sensor.camera.fov_h_deg", c.fov_h_deg, "must be below 170 deg (pinhole)");
  number("sensor.camera.baseline", s.rig.baseline_m, ">0");
  vec3InRange("sensor.camera.position", s.rig.p_BL_B, -100.0, 100.0, "m");
  vec3("sensor.camera.rpy_deg", s.rig.rpy_deg, "");
  number("sensor.camera.near", s.near_m, ">0");
  number("sensor.camera.far", s.far_m, ">0");
  if (s.far_m <= s.near_m) bad("sensor.camera.far", s.far_m, "must be beyond near");
  within("sensor.", [&] { avoidance::validate(s.matcher); });
  within("sensor.", [&] { avoidance::validate(s.filter); });
  number("sensor.depth_noise.sigma", s.noise_sigma_m, ">=0");
  number("sensor.depth_noise.sigma_quadratic", s.noise_quadratic_per_m, ">=0");
  fraction("sensor.depth_noise.dropout", s.dropout);
  number("sensor.image_noise.sigma", s.image_noise_sigma, ">=0");
  if (s.image_noise_sigma > 64.0)
    bad("sensor.image_noise.sigma", s.image_noise_sigma, "must be at most 64 grey levels");
}

}  // namespace

void validate(const Scenario& s) {
  number("duration", s.duration_s, ">0");
  inRange("duration", s.duration_s, 0.0, kMaxDuration_s, "s (a day at most)");
  integer("rates.physics_hz", s.physics_hz, 10, 100000);
  integer("rates.control_hz", s.control_hz, 1, 100000);
  if (s.physics_hz % s.control_hz != 0) {
    bad("rates.control_hz", s.control_hz, "must divide physics_hz (" + std::to_string(s.physics_hz) + ")");
  }
  detail::validate(s.vehicle);
  vec3InRange("vehicle.initial_position", s.initial_position_W, -kMaxCoordinate_m, kMaxCoordinate_m, "m");
  vec3InRange("vehicle.initial_velocity", s.initial_velocity_W, -kMaxSpeed_mps, kMaxSpeed_mps, "m/s");
  if (s.initial_position_W.z() <= s.vehicle.arm_radius_m) {
    bad("vehicle.initial_position", detail::vec3Json(s.initial_position_W),
        "must start above the ground (z above the arm radius " + json(s.vehicle.arm_radius_m).dump() + " m)");
  }
  avoidance::validate(s.field);  // says "field.KEY"
  try {
    avoidance::validate(s.converter);
  } catch (const std::invalid_argument& e) {
    // The converter's keys live in the field section of a scenario: "converter.f_max[0]" is "field.f_max[0]".
    const std::string what = e.what(), own = "converter.";
    throw std::invalid_argument("field." + (what.rfind(own, 0) == 0 ? what.substr(own.size()) : what));
  }
  avoidance::validate(s.improved, s.vehicle.arm_radius_m);  // says "assist.KEY"
  avoidance::validate(s.filter);                            // says "assist.KEY"
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const std::string at = "obstacles[" + std::to_string(i) + "]";
    validateObstacle(at, s.obstacles[i]);
    for (std::size_t k = 0; k < i; ++k) {
      if (s.obstacles[k].id == s.obstacles[i].id) {
        bad(at + ".id", s.obstacles[i].id,
            "is used by another obstacle (obstacles[" + std::to_string(k) + "])");
      }
    }
  }
  input::validate(s.pilot);  // says "pilot.KEY"
  validateSensor(s.sensor, s.physics_hz);
  fraction("scene.sky_grey", s.scene.sky_grey);
  number("scene.texture_tile", s.scene.texture_tile_m, ">0");
  haptics::validate(s.haptics);  // says "haptics.KEY"
  detail::validateUrban(s);
}

namespace detail {

namespace {

// The object under key, read by read(reader) and finished (unknown keys refused), when the key is there.
template <class Read>
void section(ObjectReader& r, const char* key, Read&& read) {
  if (!r.has(key)) return;
  auto child = r.child(key);
  read(child);
  child.finish();
}

// "assist": true or false, or {"on", "mode", and the mode's parameters}.
void readAssist(ObjectReader& r, Scenario& s) {
  if (!(r.has("assist") && r.at("assist").is_object())) {
    r.boolean("assist", s.assist);
    return;
  }
  section(r, "assist", [&](ObjectReader& a) {
    a.boolean("on", s.assist);
    std::string mode = "paper";
    a.string("mode", mode);
    if (mode != "paper" && mode != "improved" && mode != "filter")
      a.fail("mode", mode, "must be \"paper\", \"improved\" or \"filter\"");
    s.assist_mode = mode == "paper"      ? avoidance::AssistMode::kPaper
                    : mode == "improved" ? avoidance::AssistMode::kImproved
                                         : avoidance::AssistMode::kFilter;
    if (s.assist_mode == avoidance::AssistMode::kFilter)
      detail::readFilter(a, s.filter);
    else
      detail::readImproved(a, s.improved);
  });
}

// "obstacles": an array of boxes, ids 1, 2, ... unless given.
void readObstacles(ObjectReader& r, const std::string& path, Scenario& s) {
  if (!r.has("obstacles")) return;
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
    if (sampling != "volume" && sampling != "surface")
      o.fail("sampling", sampling, "must be \"volume\" or \"surface\"");
    spec.sampling = sampling == "volume" ? ObstacleSpec::Sampling::kVolume : ObstacleSpec::Sampling::kSurface;
    o.finish();
    s.obstacles.push_back(spec);
  }
}

}  // namespace

Scenario scenarioFromJson(const nlohmann::json& j, const std::string& path, const std::string& prefix) {
  ObjectReader r(j, path, prefix);
  Scenario s;
  r.string("name", s.name);
  r.string("description", s.description);
  r.string("trains", s.trains);
  r.unsignedInteger("seed", s.seed);
  r.number("duration", s.duration_s, ">0");
  section(r, "rates", [&](ObjectReader& rates) {
    rates.integer("physics_hz", s.physics_hz, 10, 100000);
    rates.integer("control_hz", s.control_hz, 1, 100000);
  });
  section(r, "vehicle", [&](ObjectReader& v) {
    detail::readVehicle(v, s.vehicle);
    v.vec3("initial_position", s.initial_position_W);
    v.vec3("initial_velocity", s.initial_velocity_W);
  });
  section(r, "field", [&](ObjectReader& f) { detail::readField(f, s.field, s.converter); });
  readAssist(r, s);
  readObstacles(r, path, s);
  section(r, "pilot", [&](ObjectReader& p) { detail::readPilot(p, s.pilot); });
  section(r, "sensor", [&](ObjectReader& sensor) { detail::readSensor(sensor, s.sensor); });
  section(r, "scene", [&](ObjectReader& scene) { detail::readScene(scene, s.scene); });
  section(r, "haptics", [&](ObjectReader& h) { detail::readHaptics(h, s.haptics); });
  // The urban sections: recordings/json/detail/urban_json.cpp.
  section(r, "city", [&](ObjectReader& c) { detail::readCity(c, s.city); });
  section(r, "wind", [&](ObjectReader& w) { detail::readWind(w, s.wind); });
  section(r, "airspace", [&](ObjectReader& a) { detail::readAirspace(a, s.airspace); });
  section(r, "traffic", [&](ObjectReader& t) { detail::readTraffic(t, s.traffic); });
  r.finish();
  // What is more than one key's range (rates that divide, unique ids, ...) is checked once, for files and
  // code.
  validated(path, prefix.empty() ? "" : prefix + ".", [&] { validate(s); });
  return s;
}

}  // namespace detail

Scenario applyOverrides(const Scenario& scenario, const std::vector<std::string>& overrides) {
  nlohmann::json j = nlohmann::json::parse(scenarioJson(scenario));
  if (!j.contains("haptics")) j["haptics"] = detail::hapticsJson(scenario.haptics);  // --set haptics.law=...
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--set", o, "", "must be key.path=value, e.g. field.mu=30");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    // The files' rules for the value too: a duplicate key ({"mu":1,"mu":2}) or deep nesting is refused.
    nlohmann::json value = nlohmann::json::parse(text, detail::ParseGuard("--set", key), false);
    if (value.is_discarded()) value = text;  // a bare word is a string
    // "assist": true is the short form of {"on": true}: assist.mode=improved opens it.
    if (key.rfind("assist.", 0) == 0 && j.contains("assist") && j["assist"].is_boolean()) {
      j["assist"] = nlohmann::json{{"on", j["assist"].get<bool>()}};
    }
    // A new mode starts from its own defaults: the keys of another mode are not its keys.
    if (key == "assist.mode" && j.contains("assist") && j["assist"].is_object() &&
        nlohmann::json(j["assist"].value("mode", "paper")) != value) {
      nlohmann::json fresh{{"on", j["assist"].value("on", true)}};
      j["assist"] = fresh;
    }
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
      if (!node->contains(part))
        throw ConfigError("--set", key, text, "names no section '" + part + "' of the scenario");
      node = &(*node)[part];
      start = dot + 1;
    }
  }
  return detail::scenarioFromJson(j, "--set", "");
}

namespace {

// The paper's mode keeps the short form every session before the improved mode wrote.
nlohmann::json assistJson(const Scenario& s) {
  if (s.assist_mode == avoidance::AssistMode::kPaper) return s.assist;
  const bool filter = s.assist_mode == avoidance::AssistMode::kFilter;
  nlohmann::json j = filter ? detail::filterJson(s.filter) : detail::improvedJson(s.improved);
  j["on"] = s.assist;
  j["mode"] = filter ? "filter" : "improved";
  return j;
}

}  // namespace

std::string assistModeName(const Scenario& s) {
  // From the JSON the scenario writes, so a mode added there is named here without a second table.
  const nlohmann::json j = assistJson(s);
  return j.is_object() ? j.value("mode", std::string("paper")) : std::string("paper");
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
  nlohmann::json j = {{"name", s.name},
                      {"description", s.description},
                      {"seed", s.seed},
                      {"duration", s.duration_s},
                      {"rates", {{"physics_hz", s.physics_hz}, {"control_hz", s.control_hz}}},
                      {"vehicle", vehicle},
                      {"field", detail::fieldJson(s.field, s.converter)},
                      {"assist", assistJson(s)},
                      {"obstacles", obstacles},
                      {"pilot", detail::pilotJson(s.pilot)},
                      {"sensor", detail::sensorJson(s.sensor)},
                      {"scene", detail::sceneJson(s.scene)}};
  // Only when it is not the default (off): sessions and scenarios from before haptics keep their bytes.
  if (const auto h = detail::hapticsJson(s.haptics); h != detail::hapticsJson(haptics::HapticsParams{}))
    j["haptics"] = h;
  // Only when present, so the headers of sessions without them stay what they were.
  if (!s.trains.empty()) j["trains"] = s.trains;
  if (!s.city.empty()) j["city"] = detail::cityJson(s.city);
  if (s.wind.enabled()) j["wind"] = detail::windJson(s.wind);
  if (!s.airspace.empty()) j["airspace"] = detail::airspaceJson(s.airspace);
  if (!s.traffic.empty()) j["traffic"] = detail::trafficJson(s.traffic);
  return j.dump(2);
}

}  // namespace pav::recordings

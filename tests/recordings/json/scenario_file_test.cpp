#include "recordings/json/scenario_file.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recordings/json/bad_scenario.hpp"
#include "recordings/json/field_case.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pav_scenario_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("the built-in head-on scenario loads with the paper's values", "[functional]") {
  const auto s = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  CHECK(s.field.mu == 20.0);
  CHECK(s.field.r_soi_m == 5.0);
  CHECK(s.field.a_max_mps2 == 5.0);
  CHECK(s.converter.f_max.isApprox(Eigen::Vector3d(10, 10, 10)));
  CHECK(s.vehicle.mass_kg == 4.0);
  CHECK(s.vehicle.arm_radius_m == 0.165);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacles[0].n_points == 500);
}

TEST_CASE("missing keys take the defaults, and the resolved scenario reads back the same", "[functional]") {
  const auto path = writeTemp("min.json", R"({"name": "min", "obstacles": [{"center": [5, 0, 1]}]})");
  const auto s = pav::recordings::loadScenario(path);
  CHECK(s.field.mu == pav::avoidance::FieldParams{}.mu);
  CHECK(s.obstacles[0].id == 1);
  const auto again = pav::recordings::loadScenario(writeTemp("min2.json", pav::recordings::scenarioJson(s)));
  CHECK(pav::recordings::scenarioJson(again) == pav::recordings::scenarioJson(s));
}

TEST_CASE("the sensor, scene and moving obstacles read and round-trip", "[functional]") {
  const auto path =
      writeTemp("vision.json", R"({"sensor": {"type": "stereo", "rate_hz": 20, "latency_s": 0.05,
      "camera": {"width": 640, "baseline": 0.12}, "matcher": {"type": "sgbm", "block_size": 5}, "range": [0.3, 8],
      "voxel_leaf": 0.05, "pixel_stride": 2, "true_velocities": true, "image_noise": {"sigma": 1.5},
      "motion_compensation": true},
      "scene": {"ground": "plain"},
      "obstacles": [{"type": "figure", "texture": "plain", "waypoints": [{"t": 0, "center": [3, 0, 0.9]},
          {"t": 2, "center": [1, 0, 0.9]}, {"t": 4, "center": [3, 0, 0.9]}], "loop": true}]})");
  const auto s = pav::recordings::loadScenario(path);
  CHECK(s.sensor.type == pav::recordings::SensorSpec::Type::kStereo);
  CHECK(s.sensor.rig.camera.width_px == 640);
  CHECK(s.sensor.rig.baseline_m == 0.12);
  CHECK(s.sensor.matcher.type == pav::avoidance::MatcherType::kSemiGlobal);
  CHECK(s.sensor.filter.max_depth_m == 8.0);
  CHECK(s.sensor.filter.pixel_stride == 2);
  CHECK(s.sensor.image_noise_sigma == 1.5);
  CHECK(s.sensor.motion_compensation);
  CHECK(s.scene.ground == pav::recordings::SceneSpec::Ground::kPlain);
  REQUIRE(s.obstacles.size() == 1);
  CHECK(s.obstacles[0].shape == pav::recordings::ObstacleSpec::Shape::kFigure);
  CHECK_FALSE(s.obstacles[0].textured);
  CHECK(s.obstacles[0].moving());
  const auto again =
      pav::recordings::loadScenario(writeTemp("vision2.json", pav::recordings::scenarioJson(s)));
  CHECK(pav::recordings::scenarioJson(again) == pav::recordings::scenarioJson(s));
}

TEST_CASE("bad scenarios fail with file, field and value", "[functional]") {
  using Catch::Contains;
  struct Case {
    const char* name;
    const char* text;
    const char* field;
    const char* value;
  };
  const Case cases[] = {
      {"unknown_key", R"({"field": {"muu": 3}})", "field.muu", "3"},
      {"negative_radius", R"({"field": {"r_soi": -2.5}})", "field.r_soi", "-2.5"},
      {"wrong_type", R"({"field": {"dynamic": "yes"}})", "field.dynamic", "\"yes\""},
      {"bad_vector", R"({"vehicle": {"inertia": [1, 2]}})", "vehicle.inertia", "[1,2]"},
      {"bad_rate", R"({"rates": {"physics_hz": 1000, "control_hz": 300}})", "rates.control_hz", "300"},
      {"bad_box", R"({"obstacles": [{"size": [1, 0, 1]}]})", "obstacles[0].size[1]", "0"},
      {"bad_pilot", R"({"pilot": {"type": "joystick"}})", "pilot.type", "joystick"},
      {"overflow", R"({"field": {"mu": 1e999}})", "", "1e999"},
      {"min_gap_floor", R"({"field": {"min_gap": 1e-20}})", "field.min_gap", "1e-20"},
      {"bad_sensor", R"({"sensor": {"type": "lidar"}})", "sensor.type", "lidar"},
      {"bad_matcher", R"({"sensor": {"matcher": {"num_disparities": 60}}})", "matcher.num_disparities", "60"},
      {"bad_block", R"({"sensor": {"matcher": {"block_size": 4}}})", "matcher.block_size", "4"},
      {"bad_range", R"({"sensor": {"range": [3, 1]}})", "range[1]", "1"},
      {"bad_camera", R"({"sensor": {"camera": {"lens": 1}}})", "sensor.camera.lens", "1"},
      {"bad_ground", R"({"scene": {"ground": "grass"}})", "scene.ground", "grass"},
      {"open_loop",
       R"({"obstacles": [{"waypoints": [{"t": 0, "center": [3,0,1]}, {"t": 2, "center": [1,0,1]}], "loop": true}]})",
       "obstacles[0].loop", "closed path"},
      {"bad_image_noise", R"({"sensor": {"image_noise": {"sigma": 80}}})", "sensor.image_noise.sigma", "80"},
      {"bad_shape", R"({"obstacles": [{"type": "sphere"}]})", "obstacles[0].type", "sphere"},
      {"bad_path",
       R"({"obstacles": [{"waypoints": [{"t": 1, "center": [0,0,1]}, {"t": 1, "center": [1,0,1]}]}]})",
       "obstacles[0].waypoints[1].t", "1"},
  };
  pav::test::requireBadScenarios(cases, writeTemp);
  SECTION("malformed JSON (a NaN is not JSON) names the byte") {
    const auto path = writeTemp("nan.json", R"({"field": {"mu": NaN}})");
    REQUIRE_THROWS_WITH(pav::recordings::loadScenario(path),
                        Contains(path) && Contains("malformed JSON at byte"));
  }
  SECTION("a missing file") {
    REQUIRE_THROWS_WITH(pav::recordings::loadScenario("/nonexistent/x.json"),
                        Contains("/nonexistent/x.json") && Contains("cannot open"));
  }
}

TEST_CASE("a field case reads points and velocities and rejects mismatches", "[functional]") {
  const auto ok = writeTemp("case.json", R"({"params": {"mu": 30, "dynamic": false},
      "vehicle_velocity": [1, 0, 0], "points": [[2, 0, 0], [3, 1, 0]]})");
  const auto c = pav::recordings::loadFieldCase(ok);
  CHECK(c.field.mu == 30.0);
  CHECK(c.field.mode == pav::avoidance::FieldMode::kStatic);
  CHECK(c.points_B.size() == 2);
  const auto bad =
      writeTemp("case_bad.json", R"({"points": [[2, 0, 0]], "point_velocities": [[0,0,0],[1,1,1]]})");
  REQUIRE_THROWS_WITH(pav::recordings::loadFieldCase(bad), Catch::Contains("point_velocities"));
  const auto bad_point = writeTemp("case_bad2.json", R"({"points": [[2, 0]]})");
  REQUIRE_THROWS_WITH(pav::recordings::loadFieldCase(bad_point), Catch::Contains("points[0]"));
}

TEST_CASE("validate(Scenario) checks a scenario built in code as the reader checks a file", "[unit]") {
  using Catch::Contains;
  using pav::recordings::Scenario;
  const auto base = [] {
    Scenario s;
    s.obstacles.resize(2);
    s.obstacles[0].id = 1;
    s.obstacles[1].id = 2;
    s.obstacles[1].waypoints = {{0.0, {5.0, 0.0, 1.0}}, {2.0, {6.0, 0.0, 1.0}}};
    return s;
  };
  CHECK_NOTHROW(pav::recordings::validate(base()));
  struct Case {
    const char* name;
    void (*spoil)(Scenario&);
    const char* message;
  };
  const Case cases[] = {
      {"rates", [](Scenario& s) { s.control_hz = 300; },
       "rates.control_hz = 300: must divide physics_hz (1000)"},
      {"physics", [](Scenario& s) { s.physics_hz = 5; }, "rates.physics_hz = 5"},
      {"ids", [](Scenario& s) { s.obstacles[1].id = 1; }, "obstacles[1].id = 1: is used by another obstacle"},
      {"waypoints", [](Scenario& s) { s.obstacles[1].waypoints[1].t_s = 0.0; },
       "obstacles[1].waypoints[1].t = 0.0"},
      {"open loop", [](Scenario& s) { s.obstacles[1].loop = true; },
       "obstacles[1].loop = true: needs a closed path"},
      {"ground", [](Scenario& s) { s.initial_position_W.z() = 0.1; },
       "vehicle.initial_position = [0.0,0.0,0.1]"},
      {"mass", [](Scenario& s) { s.vehicle.mass_kg = std::nan(""); }, "vehicle.mass"},
      {"tilt", [](Scenario& s) { s.vehicle.limits.max_tilt_rad = 2.0; }, "vehicle.max_tilt_deg"},
      {"size", [](Scenario& s) { s.obstacles[0].size_m.y() = 0.0; }, "obstacles[0].size[1] = 0.0"},
      {"min_gap", [](Scenario& s) { s.field.min_gap_m = 1e-20; }, "field.min_gap = 1e-20"},
      {"f_max", [](Scenario& s) { s.converter.f_max.y() = -1.0; }, "field.f_max[1] = -1"},
      {"far", [](Scenario& s) { s.sensor.far_m = 0.01; }, "sensor.camera.far = 0.01: must be beyond near"},
      {"matcher", [](Scenario& s) { s.sensor.matcher.num_disparities = 60; },
       "sensor.matcher.num_disparities = 60"},
      {"pilot", [](Scenario& s) { s.pilot.altitude_m = -1.0; }, "pilot.altitude"},
      {"sky", [](Scenario& s) { s.scene.sky_grey = 1.5; }, "scene.sky_grey = 1.5"},
      {"duration", [](Scenario& s) { s.duration_s = 0.0; }, "duration = 0.0"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    Scenario s = base();
    c.spoil(s);
    REQUIRE_THROWS_AS(pav::recordings::validate(s), std::invalid_argument);
    REQUIRE_THROWS_WITH(pav::recordings::validate(s), Contains(c.message));
  }
  SECTION("the reader calls it: the message names the file, and a session header's scenario its place") {
    Scenario s = base();
    s.obstacles[1].id = 1;
    const auto path = writeTemp("dup_ids.json", pav::recordings::scenarioJson(s));
    REQUIRE_THROWS_AS(pav::recordings::loadScenario(path), pav::recordings::ConfigError);
    REQUIRE_THROWS_WITH(pav::recordings::loadScenario(path),
                        Contains(path) && Contains("obstacles[1].id = 1: is used by another obstacle"));
    REQUIRE_THROWS_WITH(pav::recordings::applyOverrides(base(), {"obstacles=[{\"id\": 4}, {\"id\": 4}]"}),
                        Contains("--set") && Contains("obstacles[1].id = 4"));
  }
  SECTION("every shipped scenario passes") {
    for (const char* name : {"paper-headon", "paper-headon-stereo", "pedestrian-headon-stereo",
                             "experiment-forward-backward", "experiment-left-right", "experiment-up-down"}) {
      INFO(name);
      CHECK_NOTHROW(pav::recordings::validate(
          pav::recordings::loadScenario(std::string(PAV_SOURCE_DIR "/assets/scenarios/") + name + ".json")));
    }
  }
}

namespace {

// The listed keys of the field section, each with a value outside its range (nullopt: an enum).
struct OutOfRange {
  std::vector<std::pair<std::string, nlohmann::json>> keys;
  void operator()(const pav::avoidance::ParamInfo& i, double) { keys.emplace_back(i.key, bad(i.range)); }
  void operator()(const pav::avoidance::ParamInfo& i, const Eigen::Vector3d&) {
    keys.emplace_back(i.key, nlohmann::json::array({1.0, bad(i.range), 1.0}));
  }
  void operator()(const pav::avoidance::ParamInfo& i, pav::avoidance::FieldMode) {
    keys.emplace_back(i.key, nullptr);
  }
  static double bad(const pav::avoidance::Range& r) { return std::isinf(r.hi) ? r.lo - 1.0 : r.hi + 1.0; }
};

}  // namespace

TEST_CASE("the field section's keys and ranges come from the params lists", "[functional]") {
  OutOfRange list;
  pav::avoidance::visitParams(pav::avoidance::FieldParams{}, list);
  pav::avoidance::visitParams(pav::avoidance::ConverterParams{}, list);
  // The writer writes exactly the listed keys.
  const auto written =
      nlohmann::json::parse(pav::recordings::scenarioJson(pav::recordings::Scenario{}))["field"];
  CHECK(written.size() == list.keys.size());
  for (const auto& [key, value] : list.keys) {
    INFO(key);
    CHECK(written.contains(key));
    if (value.is_null()) continue;
    // The reader refuses a value outside the listed range, naming the key and the value.
    const auto path = writeTemp("range_" + key + ".json", nlohmann::json{{"field", {{key, value}}}}.dump());
    REQUIRE_THROWS_AS(pav::recordings::loadScenario(path), pav::recordings::ConfigError);
    const std::string shown = value.is_array() ? "field." + key + "[1]" : "field." + key;
    REQUIRE_THROWS_WITH(pav::recordings::loadScenario(path), Catch::Contains(path) && Catch::Contains(shown));
  }
  pav::recordings::Scenario s;
  s.field.fov_h_deg = 400.0;
  CHECK_THROWS_WITH(pav::recordings::validate(s),
                    Catch::Contains("field.fov_h_deg = 400: must be in (0, 360]"));
  s = {};
  s.converter.authority_fraction = 2.0;
  CHECK_THROWS_WITH(pav::recordings::validate(s),
                    Catch::Contains("field.authority_fraction = 2: must be in [0, 1]"));
}

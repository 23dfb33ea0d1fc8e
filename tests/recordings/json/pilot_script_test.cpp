#include "recordings/json/pilot_script.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "recordings/scenario/config_error.hpp"

using pav::recordings::ConfigError;
using pav::recordings::loadPilotScript;
using pav::recordings::loadStickConfig;

namespace {

std::string temp(const std::string& text) {
  static int n = 0;
  const auto p = std::filesystem::temp_directory_path() /
                 ("pav_script_test_" + std::to_string(::getpid()) + "_" + std::to_string(++n) + ".json");
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST_CASE("the shipped pilot scripts and stick configuration load", "[functional]") {
  std::size_t scripts = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PAV_SOURCE_DIR "/assets/pilots")) {
    INFO(entry.path());
    CHECK_NOTHROW(loadPilotScript(entry.path().string()));
    ++scripts;
  }
  CHECK(scripts >= 8);
  const auto ops = loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/operators-airway.json");
  CHECK(ops.human);
  CHECK(ops.task == pav::input::ScriptTask::kAutopilot);
  REQUIRE(ops.participants.size() == 3);
  CHECK(ops.participants[2].id == "novice");
  CHECK(ops.participants[2].reaction_delay_s == 0.35);
  CHECK(ops.participants[2].seed == 0);  // derived later from the session seed
  const auto stick = loadStickConfig(PAV_SOURCE_DIR "/assets/input/stick-mode2.json");
  const auto defaults = pav::input::modeDefaults(2);
  CHECK(stick.controller_axes == defaults.controller_axes);
  CHECK(stick.shaping.invert == defaults.shaping.invert);
  CHECK(stick.shaping.expo == defaults.shaping.expo);
  CHECK(stick.shaping.deadzone == defaults.shaping.deadzone);
}

TEST_CASE("timeline keyframes: degrees in, radians out, left-out channels carried over", "[unit]") {
  const auto s = loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/headon-timeline.json");
  REQUIRE(s.task == pav::input::ScriptTask::kTimeline);
  const auto& k = s.timeline.keyframes;
  REQUIRE(k.size() == 5);
  CHECK(k[1].values[1] == Approx(6.0 * M_PI / 180.0));
  CHECK(k[1].values[3] == 39.45);  // thrust carried from keyframe 0
  CHECK(s.timeline.interpolation == pav::input::Interpolation::kSmooth);
  const auto v = loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/square-velocity.json");
  CHECK(v.timeline.kind == pav::input::SetpointKind::kVelocity);
  CHECK(v.timeline.keyframes[1].values == std::array<double, 4>{0, 2, 0, 0});
}

TEST_CASE("malformed scripts: file, field and value in the message", "[unit]") {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {R"({"type": "jetpack"})", "type = \"jetpack\""},
      {R"({"name": "x"})", "type = \"(missing)\""},
      {R"({"type": "timeline", "keyframes": [{"t": 0}]})", "keyframes[0].thrust"},
      {R"({"type": "timeline", "keyframes": [{"t": 0, "thrust": 40}, {"t": 0, "pitch_deg": 3}]})",
       "keyframes[1].t = 0"},
      {R"({"type": "timeline", "keyframes": [{"t": 0, "thrust": 40, "pich_deg": 3}]})",
       "keyframes[0].pich_deg"},
      {R"({"type": "timeline", "interpolation": "cubic", "keyframes": [{"t": 0, "thrust": 1}]})",
       "interpolation"},
      {R"({"type": "autopilot", "waypoints": [[0, 0]]})", "waypoints[0]"},
      {R"({"type": "autopilot", "path": "airway", "waypoints": [[0, 0, 1]]})", "two points"},
      {R"({"type": "autopilot", "waypoints": [[0, 0, 1]], "speed": -2})", "speed = -2"},
      {R"({"type": "careless"})", "target"},
      {R"({"type": "operator", "task": {"type": "careless", "target": [1, 0, 1]}, "participants": []})",
       "participants"},
      {R"({"type": "operator", "task": {"type": "careless", "target": [1, 0, 1]},
           "participants": [{"id": "a", "gain": -1}]})",
       "participants[0].gain = -1"},
      {R"({"type": "operator", "task": {"type": "careless", "target": [1, 0, 1]},
           "participants": [{"id": "a"}, {"id": "a"}]})",
       "participants[1].id"},
      {R"({"type": "operator", "task": {"type": "operator"}, "participants": [{}]})", "task.type"},
      {R"({"type": "timeline", )", "malformed JSON"},
  };
  for (const auto& c : cases) {
    const auto path = temp(c.text);
    INFO(c.text);
    try {
      loadPilotScript(path);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find(c.expect) != std::string::npos);
    }
    std::filesystem::remove(path);
  }
}

TEST_CASE("stick configuration: mode 1 defaults, overrides, bad values named", "[unit]") {
  const auto p =
      temp(R"({"mode": 1, "expo": {"roll": 0.5}, "throttle": "absolute", "invert": {"throttle": false}})");
  const auto c = loadStickConfig(p);
  CHECK(c.controller_axes == pav::input::modeDefaults(1).controller_axes);
  CHECK(c.shaping.expo[0] == 0.5);
  CHECK(c.shaping.throttle == pav::input::ThrottleMode::kAbsolute);
  CHECK_FALSE(c.shaping.invert[3]);
  std::filesystem::remove(p);
  const std::pair<const char*, const char*> bad[] = {
      {R"({"mode": 3})", "mode = 3"},
      {R"({"axes": {"roll": "stickx"}})", "axes.roll = \"stickx\""},
      {R"({"expo": {"yaw": 2}})", "expo.yaw = 2"},
      {R"({"deadzone": 0.7})", "deadzone = 0.7"},
      {R"({"calibration": {"pitch": {"min": 0.5}}})", "calibration.pitch.centre"},
      {R"({"throttle": "sideways"})", "throttle"},
      {R"({"raw_axes": {"yaw": -1}})", "raw_axes.yaw = -1"},
  };
  for (const auto& [text, expect] : bad) {
    const auto path = temp(text);
    INFO(text);
    CHECK_THROWS_WITH(loadStickConfig(path), Catch::Contains(path) && Catch::Contains(expect));
    std::filesystem::remove(path);
  }
}

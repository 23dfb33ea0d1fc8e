// --pilot and `devices` as a user meets them: exit codes and messages.
#include "trainer/session/pilots.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "recordings/scenario/config_error.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out, err;
};

Result run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "pav_pilots_test";
  fs::create_directories(dir);
  static int calls = 0;
  const std::string base = (dir / (std::to_string(::getpid()) + "." + std::to_string(++calls))).string();
  const int rc = std::system(
      (std::string(PAV_TRAINER_EXE) + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  std::stringstream out, err;
  out << std::ifstream(base + ".out").rdbuf();
  err << std::ifstream(base + ".err").rdbuf();
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out.str(), err.str()};
}

std::string temp(const std::string& name, const std::string& text) {
  const auto path = fs::temp_directory_path() / "pav_pilots_test" / (std::to_string(::getpid()) + name);
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

const std::string kFly = "fly --scenario " PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json ";

}  // namespace

TEST_CASE("the pilot option parses its forms and refuses others", "[unit]") {
  using K = pav::trainer::PilotChoice::Kind;
  CHECK(pav::trainer::parsePilotChoice("cruise").kind == K::kCruise);
  CHECK(pav::trainer::parsePilotChoice("joystick").index == 0);
  CHECK(pav::trainer::parsePilotChoice("joystick:12").index == 12);
  CHECK(pav::trainer::parsePilotChoice("script:a/b.json").file == "a/b.json");
  CHECK(pav::trainer::parsePilotChoice("replay:s.json").kind == K::kReplay);
  for (const char* bad : {"joystick:", "joystick:-1", "joystick:x", "script:", "autopilot", "cruise:1"}) {
    INFO(bad);
    CHECK_THROWS_AS(pav::trainer::parsePilotChoice(bad), pav::recordings::ConfigError);
  }
}

TEST_CASE("the start flight mode: --flight-mode wins, else the lesson's, and the novice lessons fly position",
          "[unit]") {
  using pav::trainer::PilotChoice;
  using pav::trainer::startFlightMode;
  const PilotChoice kb{PilotChoice::Kind::kKeyboard, 0, ""}, pad{PilotChoice::Kind::kJoystick, 0, ""},
      script{PilotChoice::Kind::kScript, 0, "x.json"};
  pav::recordings::LessonSpec lesson;
  lesson.flight_mode = "position";
  CHECK(startFlightMode(kb, "", &lesson) == "position");
  CHECK(startFlightMode(pad, "", &lesson) == "position");
  CHECK(startFlightMode(kb, "manual", &lesson) == "manual");  // the command line wins
  CHECK(startFlightMode(kb, "", nullptr).empty());            // no lesson: the pilot's default
  CHECK(startFlightMode(script, "", &lesson).empty());        // scripts have no modes
  // The first three lessons of the course (the novice ones) start a keyboard or pad in position mode.
  for (const char* name : {"hover-and-hold", "first-gates", "corridor"}) {
    INFO(name);
    const auto spec =
        pav::recordings::loadLesson(PAV_SOURCE_DIR "/assets/lessons/" + std::string(name) + ".json");
    CHECK(spec.flight_mode == "position");
  }
}

TEST_CASE("fly --pilot script: records the scripted pilot and its participant", "[functional]") {
  const auto out =
      (fs::temp_directory_path() / "pav_pilots_test" / (std::to_string(::getpid()) + "op.json")).string();
  const auto r = run(kFly +
                     "--duration 3 --pilot script:" PAV_SOURCE_DIR
                     "/assets/pilots/operators-airway.json --participant novice --record " +
                     out);
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  const std::string text = j.dump();
  CHECK(text.find("operator(autopilot)") != std::string::npos);
  CHECK(text.find("participant novice") != std::string::npos);
  fs::remove(out);
  CHECK(run(kFly + "--duration 2 --pilot script:" PAV_SOURCE_DIR "/assets/pilots/careless.json").status == 0);
}

TEST_CASE("bad pilot input: a message naming what is wrong, exit status 2", "[functional]") {
  struct Case {
    std::string args, expect;
  };
  const auto bad_script = temp("bad_script.json", R"({"type": "timeline", "keyframes": [{"t": 0}]})");
  const auto bad_map = temp("bad_map.txt", "030000005e0400008e02000010010000,Pad,a:b0,wings:b1,\n");
  const auto bad_stick = temp("bad_stick.json", R"({"deadzone": 2})");
  const Case cases[] = {
      {kFly + "--pilot joystick:7", "joystick:7: no such device"},
      {kFly + "--pilot joystick:x", "--pilot = joystick:x"},
      {kFly + "--pilot helicopter", "--pilot = helicopter"},
      {kFly + "--pilot script:/nonexistent.json", "/nonexistent.json"},
      {kFly + "--pilot script:" + bad_script, bad_script + ": keyframes[0].thrust"},
      {kFly + "--pilot script:" PAV_SOURCE_DIR "/assets/pilots/operators-airway.json --participant zed",
       "--participant = zed"},
      {kFly + "--pilot joystick --mappings " + bad_map, bad_map + ": line 1"},
      {kFly + "--pilot joystick --stick " + bad_stick, bad_stick + ": deadzone = 2"},
      {kFly + "--pilot replay:x.json", "x.json: --pilot = x.json: does not exist"},  // the file policy
      {"devices --mappings " + bad_map, "unknown control 'wings'"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    INFO(c.args << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
  }
}

TEST_CASE("devices lists what is connected (none here)", "[functional]") {
  const auto r = run("devices");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK_FALSE(r.out.empty());  // "no joystick or gamepad connected" on a CI machine, else the list
}

// CI flies every built-in scenario: the list of `pavtrainer scenarios`, each flown with the pilot it names.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "trainer/cli/run_cli.hpp"

namespace {

// The output and the messages, as a terminal shows them.
std::string capture(const std::string& args, int& rc) {
  const auto r = pav::test::runCli(std::filesystem::current_path(), args, "", 3600);
  rc = r.status;
  return r.out + r.err;
}

}  // namespace

TEST_CASE("every built-in scenario listed by `pavtrainer scenarios` flies with its scripted pilot",
          "[functional]") {
  int rc = 0;
  const std::string listing = capture("scenarios", rc);
  REQUIRE(rc == 0);
  std::istringstream lines(listing);
  std::string line;
  std::getline(lines, line);  // the header
  std::vector<std::string> names;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string name, duration, unit, pilot;
    f >> name >> duration >> unit >> pilot;
    if (name.empty()) continue;
    names.push_back(name);
    INFO(line);
    const auto record = (std::filesystem::temp_directory_path() / ("pav_ci_" + name + ".json")).string();
    // Camera scenarios are flown for 5 s (the stereo matcher is the slow part); points scenarios in full.
    const bool camera = name.find("stereo") != std::string::npos;
    std::string args = (pilot == "(experiment)" ? "experiment" : "fly") + std::string(" --scenario ") + name +
                       " --record " + record + " --overwrite";
    if (pilot == "airway-autopilot") args += " --pilot script:airway-autopilot";
    if (camera || pilot == "(experiment)") args += " --duration 5";
    const std::string out = capture(args, rc);
    INFO(out);
    REQUIRE(rc == 0);
    std::ifstream in(record);
    const auto s = nlohmann::json::parse(in);
    REQUIRE(s["summary"]["status"] == "completed");
    if (pilot == "airway-autopilot") {
      // Through every gate in order (none missed), nothing hit, with the assist on.
      std::size_t gates = 0;
      for (const auto& e : s["events"]) {
        INFO(e.dump());
        REQUIRE(e["type"] != "gate_missed");
        if (e["type"] != "gate") continue;
        ++gates;
        REQUIRE(e["detail"].get<std::string>().find("gate " + std::to_string(gates) + " passed in order") ==
                0);
      }
      REQUIRE(gates == s["header"]["scenario"]["airspace"]["gates"].size());
      REQUIRE(s["summary"]["collisions"] == 0);
      REQUIRE(s["header"]["scenario"]["assist"] != false);
    }
  }
  for (const char* required : {"downtown-airways", "narrow-gap", "gusty-street", "traffic-merge",
                               "study-dense-traffic", "crossing-traffic", "u-trap", "paper-headon"})
    REQUIRE(std::find(names.begin(), names.end(), required) != names.end());
}

TEST_CASE("the simulated participants fly every built-in route through its gates", "[functional]") {
  // operators-route: the airway autopilot's task through the operator model (delay, lag, remnant). They are
  // not held to 0 collisions (a novice's remnant in narrow-gap gets past the paper's field:
  // docs/airspace.md); they must follow the route: the session completes and its gates are flown, the first
  // one at least.
  int rc = 0;
  const std::string listing = capture("scenarios", rc);
  REQUIRE(rc == 0);
  std::istringstream lines(listing);
  std::string line;
  std::getline(lines, line);
  std::size_t flown = 0;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string name, duration, unit, pilot;
    f >> name >> duration >> unit >> pilot;
    if (pilot != "airway-autopilot") continue;
    for (const char* participant : {"expert", "typical", "novice"}) {
      INFO(name << " flown by " << participant);
      const auto record =
          (std::filesystem::temp_directory_path() / ("pav_op_" + name + "_" + participant + ".json"))
              .string();
      const std::string out =
          capture("fly --scenario " + name + " --pilot script:operators-route --participant " + participant +
                      " --record " + record + " --overwrite",
                  rc);
      INFO(out);
      REQUIRE(rc == 0);
      std::ifstream in(record);
      const auto s = nlohmann::json::parse(in);
      REQUIRE(s["summary"]["status"] == "completed");
      REQUIRE(s["header"]["participant"] == participant);
      bool first_gate = false;
      for (const auto& e : s["events"])
        if (e["type"] == "gate" && e["detail"].get<std::string>().rfind("gate 1 passed", 0) == 0)
          first_gate = true;
      REQUIRE(first_gate);
      ++flown;
    }
  }
  REQUIRE(flown >= 3 * 7);
}

TEST_CASE("the simulated participants fly every built-in route through the safety filter without a contact",
          "[functional]") {
  // Issue 23: assist.mode = filter on every route, expert, typical and novice: no contact with an obstacle or
  // the ground, the session completed. (Gates are not required here: in narrow-gap the filter's margin, 0.35
  // m from the 0.5 m lattice, leaves the typical and novice participants' remnant too little room to thread
  // the gate's gap, and they hold short of it: docs/field.md.)
  int rc = 0;
  const std::string listing = capture("scenarios", rc);
  REQUIRE(rc == 0);
  std::istringstream lines(listing);
  std::string line;
  std::getline(lines, line);
  std::size_t flown = 0;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string name, duration, unit, pilot;
    f >> name >> duration >> unit >> pilot;
    if (pilot != "airway-autopilot") continue;
    for (const char* participant : {"expert", "typical", "novice"}) {
      INFO(name << " flown by " << participant << " through the filter");
      const auto record =
          (std::filesystem::temp_directory_path() / ("pav_opf_" + name + "_" + participant + ".json"))
              .string();
      const std::string out =
          capture("fly --scenario " + name + " --pilot script:operators-route --participant " + participant +
                      " --set assist.mode=filter --record " + record + " --overwrite",
                  rc);
      INFO(out);
      REQUIRE(rc == 0);
      std::ifstream in(record);
      const auto s = nlohmann::json::parse(in);
      CHECK(s["summary"]["status"] == "completed");
      CHECK(s["summary"]["collisions"] == 0);
      CHECK(s["summary"]["ground_contacts"] == 0);
      ++flown;
    }
  }
  REQUIRE(flown >= 3 * 7);
}

// CI flies every built-in scenario: the list of `pavtrainer scenarios`, each flown with the pilot it names.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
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

// The scenarios a listing row names the airway autopilot for: the built-in routes.
std::vector<std::string> routes() {
  std::vector<std::string> names;
  for (const auto& row : pav::test::listingRows(std::filesystem::current_path(), "scenarios"))
    if (row.size() >= 4 && row[3] == "airway-autopilot") names.push_back(row[0]);
  return names;
}

// Every route flown by the expert, typical and novice participants of operators-route (the operator model),
// with extra options; each session to check. Returns the number of flights.
std::size_t flyRoutes(
    const std::string& extra, const std::string& tag,
    const std::function<void(const nlohmann::json& session, const std::string& participant)>& check) {
  std::size_t flown = 0;
  for (const auto& name : routes()) {
    for (const char* participant : {"expert", "typical", "novice"}) {
      INFO(name << " flown by " << participant << extra);
      const auto record =
          (std::filesystem::temp_directory_path() / ("pav_" + tag + "_" + name + "_" + participant + ".json"))
              .string();
      int rc = 0;
      const std::string out =
          capture("fly --scenario " + name + " --pilot script:operators-route --participant " + participant +
                      extra + " --record " + record + " --overwrite",
                  rc);
      INFO(out);
      REQUIRE(rc == 0);
      std::ifstream in(record);
      check(nlohmann::json::parse(in), participant);
      ++flown;
    }
  }
  return flown;
}

}  // namespace

TEST_CASE("every built-in scenario listed by `pavtrainer scenarios` flies with its scripted pilot",
          "[functional]") {
  std::vector<std::string> names;
  for (const auto& row : pav::test::listingRows(std::filesystem::current_path(), "scenarios")) {
    REQUIRE(row.size() >= 4);
    const std::string &name = row[0], &pilot = row[3];
    names.push_back(name);
    INFO(name << " " << pilot);
    const auto record = (std::filesystem::temp_directory_path() / ("pav_ci_" + name + ".json")).string();
    // Camera scenarios are flown for 5 s (the stereo matcher is the slow part); points scenarios in full.
    const bool camera = name.find("stereo") != std::string::npos;
    std::string args = (pilot == "(experiment)" ? "experiment" : "fly") + std::string(" --scenario ") + name +
                       " --record " + record + " --overwrite";
    if (pilot == "airway-autopilot") args += " --pilot script:airway-autopilot";
    if (camera || pilot == "(experiment)") args += " --duration 5";
    int rc = 0;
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
  const auto flown = flyRoutes("", "op", [](const nlohmann::json& s, const std::string& participant) {
    REQUIRE(s["summary"]["status"] == "completed");
    REQUIRE(s["header"]["participant"] == participant);
    bool first_gate = false;
    for (const auto& e : s["events"])
      if (e["type"] == "gate" && e["detail"].get<std::string>().rfind("gate 1 passed", 0) == 0)
        first_gate = true;
    REQUIRE(first_gate);
  });
  REQUIRE(flown >= 3 * 7);
}

TEST_CASE("the simulated participants fly every built-in route through the safety filter without a contact",
          "[functional]") {
  // assist.mode = filter on every route, expert, typical and novice: no contact with an obstacle or
  // the ground, the session completed. (Gates are not required here: in narrow-gap the filter's margin, 0.35
  // m from the 0.5 m lattice, leaves the typical and novice participants' remnant too little room to thread
  // the gate's gap, and they hold short of it: docs/field.md.)
  const auto flown =
      flyRoutes(" --set assist.mode=filter", "opf", [](const nlohmann::json& s, const std::string&) {
        CHECK(s["summary"]["status"] == "completed");
        CHECK(s["summary"]["collisions"] == 0);
        CHECK(s["summary"]["ground_contacts"] == 0);
      });
  REQUIRE(flown >= 3 * 7);
}

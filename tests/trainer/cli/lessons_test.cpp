// CI flies every lesson of the course with the pilot each names, and each passes; `progress` over the
// sessions; real flights that fail (assist off where it must be on, a time limit too short); bad lessons.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;

// The output and the messages, as a terminal shows them.
std::string capture(const std::string& args, int& rc) {
  const auto r = pav::test::runCli(fs::current_path(), args, "", 3600);
  rc = r.status;
  return r.out + r.err;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

fs::path freshDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("every lesson of the course flies and passes with its pilot and progress lists them",
          "[functional]") {
  std::vector<std::string> names;
  for (const auto& row : pav::test::listingRows(fs::current_path(), "lessons"))
    if (row.size() >= 2) names.push_back(row[1]);
  int rc = 0;
  REQUIRE(names == std::vector<std::string>{"hover-and-hold", "first-gates", "corridor",
                                            "obstacle-with-assist", "downtown-traffic-no-assist"});
  const fs::path dir = freshDir("pav_lessons_course");
  for (const auto& name : names) {
    const fs::path record = dir / (name + ".json");
    const std::string out =
        capture("fly --lesson " + name + " --record " + record.string() + " --participant trainee-1", rc);
    INFO(out);
    REQUIRE(rc == 0);
    REQUIRE(out.find("lesson       " + name + ": PASSED") != std::string::npos);
    REQUIRE(out.find("debrief      max speed") != std::string::npos);
    const auto s = readJson(record);
    REQUIRE(s["header"]["lesson"]["content"]["name"] == name);
    REQUIRE(s["summary"]["lesson"]["passed"] == true);
    REQUIRE(s["summary"]["lesson"]["score"].get<double>() >=
            0.9 * s["summary"]["lesson"]["max_score"].get<double>());
    if (name == "downtown-traffic-no-assist") REQUIRE(s["header"]["assist"] == false);
    if (name == "obstacle-with-assist") REQUIRE(s["summary"]["debrief"]["time_in_field"] > 1.0);
    // stderr is not a terminal here: no progress bar in the output.
    REQUIRE(out.find(" real time  ETA ") == std::string::npos);
  }
  // A lesson session replays bit for bit, and replay --record keeps its lesson: the header's and the result.
  const fs::path again = freshDir("pav_lessons_course_replayed");
  for (const char* name : {"first-gates", "hover-and-hold"}) {
    const fs::path replayed = again / (std::string(name) + ".json");
    const std::string out = capture(
        "replay " + (dir / (std::string(name) + ".json")).string() + " --record " + replayed.string(), rc);
    INFO(out);
    REQUIRE(rc == 0);
    REQUIRE(out.find("replay identical") != std::string::npos);
    const auto original = readJson(dir / (std::string(name) + ".json")), re = readJson(replayed);
    CHECK(re["header"]["lesson"] == original["header"]["lesson"]);
    CHECK(re["summary"]["lesson"] == original["summary"]["lesson"]);
  }
  fs::remove_all(again);
  const std::string progress = capture("progress " + dir.string() + " --json " + (dir / "p.out").string() +
                                           " --csv " + (dir / "p.csv").string(),
                                       rc);
  INFO(progress);
  REQUIRE(rc == 0);
  REQUIRE(progress.find("participant trainee-1") != std::string::npos);
  for (const auto& name : names) REQUIRE(progress.find(name) != std::string::npos);
  const auto pj = readJson(dir / "p.out");
  REQUIRE(pj["lessons"].size() == names.size());
  for (const auto& l : pj["lessons"]) REQUIRE(l["passed"] == true);
  REQUIRE(pj["lessons"][0]["lesson"] == "hover-and-hold");  // the course order
  fs::remove_all(dir);
}

TEST_CASE("real flights that fail a lesson say why", "[functional]") {
  int rc = 0;
  const fs::path dir = freshDir("pav_lessons_fail");
  // The obstacle lesson needs the assist: without it the cruise pilot hits the cube.
  std::string out = capture(
      "fly --lesson obstacle-with-assist --no-assist --record " + (dir / "no-assist.json").string(), rc);
  INFO(out);
  REQUIRE(rc == 3);  // a failed lesson exits 3 (docs/lessons.md)
  REQUIRE(out.find("lesson       obstacle-with-assist: FAILED") != std::string::npos);
  REQUIRE(out.find("flown with the assist off") != std::string::npos);
  REQUIRE(out.find("  clearance   FAIL") != std::string::npos);
  // A copy of first-gates with a 5 s limit: the same flight is too slow.
  std::ifstream in(PAV_SOURCE_DIR "/assets/lessons/first-gates.json");
  auto lesson = nlohmann::json::parse(in);
  lesson["time_limit"] = 5.0;
  lesson["scenario"] = PAV_SOURCE_DIR "/assets/scenarios/lesson-first-gates.json";
  std::ofstream(dir / "quick.json") << lesson.dump();
  out = capture(
      "fly --lesson " + (dir / "quick.json").string() + " --record " + (dir / "quick-s.json").string(), rc);
  INFO(out);
  REQUIRE(rc == 3);
  REQUIRE(out.find("lesson       first-gates: FAILED") != std::string::npos);
  REQUIRE(out.find("  time_limit  FAIL") != std::string::npos);
  REQUIRE(out.find("  gates       ok") != std::string::npos);
  // progress: two lessons, neither passed; the lesson file copied in the folder is no session and is skipped.
  out = capture("progress " + dir.string(), rc);
  INFO(out);
  REQUIRE(rc == 0);
  REQUIRE(out.find("skipped") != std::string::npos);
  REQUIRE(out.find("latest fail") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("bad lessons and lesson options are refused with exit 2, nothing written", "[functional]") {
  int rc = 0;
  const fs::path dir = freshDir("pav_lessons_bad");
  std::string out = capture("fly --lesson no-such-lesson", rc);
  REQUIRE(rc == 2);
  REQUIRE(out.find("--lesson = no-such-lesson: is neither a file nor a built-in name") != std::string::npos);
  REQUIRE(out.find("first-gates") != std::string::npos);  // the list of built-in lessons
  out = capture("fly --lesson first-gates --scenario paper-headon", rc);
  REQUIRE(rc == 2);
  REQUIRE(out.find("--scenario = paper-headon: is the lesson's own") != std::string::npos);
  std::ifstream in(PAV_SOURCE_DIR "/assets/lessons/corridor.json");
  auto lesson = nlohmann::json::parse(in);
  lesson["flight_mode"] = "acro";
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << lesson.dump();
  out = capture("fly --lesson " + bad + " --record " + (dir / "s.json").string(), rc);
  REQUIRE(rc == 2);
  REQUIRE(out.find(bad + ": flight_mode = \"acro\": must be \"manual\", \"altitude\" or \"position\"") !=
          std::string::npos);
  lesson["flight_mode"] = "position";
  lesson["time_limit"] = -1;
  std::ofstream(bad) << lesson.dump();
  out = capture("fly --lesson " + bad + " --record " + (dir / "s.json").string(), rc);
  REQUIRE(rc == 2);
  REQUIRE(out.find(bad + ": time_limit = -1: must be a finite number > 0") != std::string::npos);
  // A corridor criterion on a scenario without an airway.
  lesson["time_limit"] = 10;
  lesson["scenario"] = "paper-headon";
  std::ofstream(bad) << lesson.dump();
  out = capture("fly --lesson " + bad + " --record " + (dir / "s.json").string(), rc);
  INFO(out);
  REQUIRE(rc == 2);
  REQUIRE(out.find(bad + ": criteria.corridor") != std::string::npos);
  REQUIRE_FALSE(fs::exists(dir / "s.json"));
  REQUIRE_FALSE(fs::exists(dir / "s.json.journal"));
  out = capture("progress " + bad, rc);
  REQUIRE(rc == 2);
  REQUIRE(out.find("is not a folder of sessions") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("a lesson's SAGAT probes: the model answers them, a headless scripted pilot flies without them",
          "[functional]") {
  int rc = 0;
  const fs::path dir = freshDir("pav_lessons_sagat");
  std::ifstream in(PAV_SOURCE_DIR "/assets/lessons/first-gates.json");
  auto lesson = nlohmann::json::parse(in);
  lesson["scenario"] = PAV_SOURCE_DIR "/assets/scenarios/lesson-first-gates.json";
  lesson["sagat"] = {{"times_s", {4.0, 9.0}}, {"queries", {"gate", "altitude"}}};
  std::ofstream(dir / "probed.json") << lesson.dump();
  // Its own scripted pilot, no window: nobody to ask; the lesson is flown and passed all the same.
  std::string out = capture(
      "fly --lesson " + (dir / "probed.json").string() + " --record " + (dir / "scripted.json").string(), rc);
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(out.find("the lesson's SAGAT probes are not asked") != std::string::npos);
  CHECK_FALSE(readJson(dir / "scripted.json").contains("sagat"));
  // A simulated participant: its model answers both probes, gate and altitude, stored in the session.
  out = capture("fly --lesson " + (dir / "probed.json").string() +
                    " --pilot script:operators-route --participant typical --record " +
                    (dir / "model.json").string(),
                rc);
  INFO(out);
  REQUIRE((rc == 0 || rc == 3));  // passed or not, the probes are asked
  const auto s = readJson(dir / "model.json");
  REQUIRE(s.contains("sagat"));
  CHECK(s["sagat"]["source"] == "model");
  REQUIRE(s["sagat"]["probes"].size() == 2);
  for (const auto& p : s["sagat"]["probes"]) {
    REQUIRE(!p["items"].empty());
    CHECK(p["items"].back()["query"] == "altitude");  // only the queries named, in the fixed order
    for (const auto& it : p["items"]) CHECK((it["query"] == "gate" || it["query"] == "altitude"));
  }
  // --sagat on the command line wins over the lesson's.
  out = capture("fly --lesson " + (dir / "probed.json").string() +
                    " --pilot script:operators-route --participant typical --sagat 2 --record " +
                    (dir / "own.json").string(),
                rc);
  INFO(out);
  REQUIRE(readJson(dir / "own.json")["sagat"]["probes"].size() == 1);
  fs::remove_all(dir);
}

// Experiment files and their cells (trainer/study, recordings/experiment): the counterbalanced orders checked
// against their defining properties, the cell enumeration against a hand count, and the validator's messages.
#include "trainer/study/study.hpp"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "recordings/analysis/analysis.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "support/config_error_of.hpp"

namespace {
namespace fs = std::filesystem;
using pav::recordings::ConfigError;

const std::string kSchema = PAV_SOURCE_DIR "/assets/schema/experiment-v1.schema.json";

fs::path tmp(const std::string& name) {
  static const fs::path d = [] {
    auto p = fs::temp_directory_path() / ("pav_study_test." + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d / name;
}

std::string write(const std::string& name, const std::string& text) {
  const auto p = tmp(name);
  std::ofstream(p) << text;
  return p.string();
}

std::string message(const std::string& path) {
  return pav::test::configErrorOf([&] { return pav::recordings::loadExperiment(path, kSchema); });
}

// The message of the study loader's error on the file at `path`.
std::string studyError(const std::string& path) {
  return pav::test::configErrorOf([&] { return pav::study::loadStudy(path, kSchema); });
}

const char* kBase = R"({"format": "pavtrainer-experiment", "format_version": 1, "name": "t",
  "conditions": [{"name": "a", "assist": false}, {"name": "b"}, {"name": "c", "haptics": "force"}],
  "scenarios": ["paper-headon"],
  "participants": [{"id": "P1", "script": "operators-airway", "model": "typical"}, {"id": "P2", "script": "operators-airway", "model": "novice"}],
  "seeds": [1, 2])";

}  // namespace

TEST_CASE("Williams squares: every row a permutation, every ordered pair adjacent equally often", "[unit]") {
  for (std::size_t n = 2; n <= 7; ++n) {
    const auto rows = pav::study::conditionOrders(n, "williams");
    REQUIRE(rows.size() == (n % 2 == 0 ? n : 2 * n));
    std::map<std::pair<std::size_t, std::size_t>, int> follows;
    std::vector<std::map<std::size_t, int>> at(n);
    for (const auto& r : rows) {
      REQUIRE(std::set<std::size_t>(r.begin(), r.end()).size() == n);
      for (std::size_t j = 0; j < n; ++j) ++at[j][r[j]];
      for (std::size_t j = 0; j + 1 < n; ++j) ++follows[{r[j], r[j + 1]}];
    }
    // Latin: each condition once per position (per square); carry-over: each ordered pair equally often.
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t c = 0; c < n; ++c) CHECK(at[j][c] == static_cast<int>(rows.size() / n));
    CHECK(follows.size() == n * (n - 1));
    for (const auto& [pair, count] : follows) CHECK(count == (n % 2 == 0 ? 1 : 2));
  }
  CHECK(pav::study::conditionOrders(4, "williams")[0] == std::vector<std::size_t>{0, 1, 3, 2});
  CHECK(pav::study::conditionOrders(3, "latin")[1] == std::vector<std::size_t>{1, 2, 0});
  CHECK(pav::study::conditionOrders(3, "fixed").size() == 1);
}

TEST_CASE("an experiment's cells: participants x conditions in their order x scenarios x seeds", "[unit]") {
  const auto path = write("base.json", std::string(kBase) + "}");
  const auto s = pav::study::loadStudy(path, kSchema);
  REQUIRE(s.cellCount() == 2 * 3 * 1 * 2);
  std::set<std::string> hashes;
  std::map<std::string, std::vector<std::string>> order;  // participant -> conditions as flown
  for (std::size_t i = 0; i < s.cellCount(); ++i) {
    const auto c = s.cell(i);
    CHECK(c.index == i);
    hashes.insert(c.config_hash);
    if (c.seed_index == 0) order[c.participant_id].push_back(c.condition_name);
    CHECK(c.session == pav::study::cellPath(pav::study::StudyKind::kExperiment, i));
  }
  CHECK(hashes.size() == s.cellCount());  // every cell its own configuration
  // 3 conditions, Williams: P1 row 0 = a, b, c; P2 row 1 = b, c, a.
  CHECK(order["P1"] == std::vector<std::string>{"a", "b", "c"});
  CHECK(order["P2"] == std::vector<std::string>{"b", "c", "a"});
  const auto c5 = s.cell(5);  // P1, position 2 (c), seed 2
  CHECK(c5.participant_id == "P1");
  CHECK(c5.condition_name == "c");
  CHECK(c5.seed == 2);
  CHECK(std::find(c5.fly_args.begin(), c5.fly_args.end(), "--haptics") != c5.fly_args.end());
  CHECK(std::find(s.cell(0).fly_args.begin(), s.cell(0).fly_args.end(), "--no-assist") !=
        s.cell(0).fly_args.end());
  // The same file again: the same hashes (nothing depends on time or place).
  CHECK(pav::study::loadStudy(path, kSchema).cell(5).config_hash == c5.config_hash);
}

TEST_CASE("a malformed experiment names the file, the field and the value", "[unit]") {
  const std::string b = kBase;
  const auto bad = [&](const std::string& name, const std::string& text) {
    return message(write(name, text));
  };
  CHECK_THAT(bad("json.json", "{\"format\": "), Catch::Contains("json.json"));
  auto m = bad("assist.json", b + R"(, "duration": -3})");
  CHECK_THAT(m, Catch::Contains("assist.json") && Catch::Contains("duration") && Catch::Contains("-3"));
  m = bad("key.json", b + R"(, "colour": "red"})");
  CHECK_THAT(m, Catch::Contains("key.json"));
  m = bad("haptics.json",
          std::string(kBase).replace(std::string(kBase).find("\"force\""), 7, "\"buzz\"") + "}");
  CHECK_THAT(m, Catch::Contains("conditions[2].haptics") && Catch::Contains("buzz"));
  m = bad("dup.json",
          std::string(kBase).replace(std::string(kBase).find("{\"name\": \"b\"}"), 13, "{\"name\": \"a\"}") +
              "}");
  CHECK_THAT(m, Catch::Contains("conditions[1].name") && Catch::Contains("is used by another condition"));
  m = bad("seeds.json", std::string(kBase).replace(std::string(kBase).find("[1, 2]"), 6, "[3, 3]") + "}");
  CHECK_THAT(m, Catch::Contains("seeds[1]") && Catch::Contains("3"));
}

TEST_CASE("semantic checks: a label that contradicts its assist, an override that does not apply", "[unit]") {
  std::string b = kBase;
  b.replace(b.find("{\"name\": \"a\", \"assist\": false}"), 30,
            "{\"name\": \"assist-on\", \"assist\": false}");
  std::string m = studyError(write("label.json", b + "}"));
  CHECK_THAT(m, Catch::Contains("label.json") && Catch::Contains("conditions[0].name") &&
                    Catch::Contains("assist-on"));
  b = kBase;
  b.replace(b.find("{\"name\": \"b\"}"), 13, "{\"name\": \"b\", \"set\": [\"field.mew=3\"]}");
  m = studyError(write("set.json", b + "}"));
  CHECK_THAT(
      m, Catch::Contains("set.json") && Catch::Contains("conditions[1].set") && Catch::Contains("field.mew"));
  b = kBase;
  b.replace(b.find("\"model\": \"typical\""), 18, "\"model\": \"ace\"");
  m = studyError(write("model.json", b + "}"));
  CHECK_THAT(m,
             Catch::Contains("model.json") && Catch::Contains("participants[0]") && Catch::Contains("ace"));
}

TEST_CASE("the t quantile and the paired comparison against textbook values", "[unit]") {
  // t_{0.975} for 1, 4, 9, 29 df (tables: 12.706, 2.776, 2.262, 2.045); large df tends to 1.960.
  CHECK(pav::recordings::studentTQuantile(0.975, 1) == Approx(12.7062).epsilon(1e-4));
  CHECK(pav::recordings::studentTQuantile(0.975, 4) == Approx(2.7764).epsilon(1e-4));
  CHECK(pav::recordings::studentTQuantile(0.975, 9) == Approx(2.2622).epsilon(1e-4));
  CHECK(pav::recordings::studentTQuantile(0.975, 29) == Approx(2.0452).epsilon(1e-4));
  CHECK(pav::recordings::studentTQuantile(0.975, 1e6) == Approx(1.95996).epsilon(1e-4));
}

TEST_CASE("within-subject: per-participant means, paired differences, a t interval (hand computed)",
          "[unit]") {
  using pav::recordings::AnalyzedSession;
  std::vector<AnalyzedSession> s;
  const auto add = [&](const char* p, const char* c, double v) {
    AnalyzedSession a;
    a.participant = p;
    a.condition = c;
    a.metrics.time_below_clearance_s = v;
    s.push_back(a);
  };
  add("P1", "A", 1);
  add("P1", "B", 2);
  add("P2", "B", 5);  // order of sessions does not matter
  add("P2", "A", 2);
  add("P3", "A", 1);
  add("P3", "B", 0);
  add("P3", "B", 2);  // P3's B is the mean of two sessions: 1
  const auto paired = pav::recordings::withinSubject(s);
  const auto it = std::find_if(paired.begin(), paired.end(),
                               [](const auto& r) { return r.metric == "time_below_clearance"; });
  REQUIRE(it != paired.end());
  CHECK(it->condition_a == "A");
  CHECK(it->condition_b == "B");
  REQUIRE(it->n == 3);
  // d = 1, 3, 0: mean 4/3, sd sqrt(7/3), se sd/sqrt(3), t_{0.975, 2} = 4.302653
  CHECK(*it->mean_diff == Approx(4.0 / 3.0));
  CHECK(*it->sd_diff == Approx(std::sqrt(7.0 / 3.0)));
  CHECK(*it->t_crit == Approx(4.302653).epsilon(1e-5));
  CHECK(*it->ci_low == Approx(4.0 / 3.0 - 4.302653 * std::sqrt(7.0 / 3.0) / std::sqrt(3.0)).epsilon(1e-5));
  CHECK(*it->ci_high == Approx(4.0 / 3.0 + 4.302653 * std::sqrt(7.0 / 3.0) / std::sqrt(3.0)).epsilon(1e-5));
  CHECK(*it->mean_a == Approx(4.0 / 3.0));
  CHECK(*it->mean_b == Approx(8.0 / 3.0));
  // The CSV has the documented header and one row per metric (one pair of conditions).
  const auto csv = pav::recordings::pairedCsv(paired);
  CHECK(csv.rfind("metric,unit,condition_a,condition_b,n,mean_a,mean_b,mean_diff,sd_diff,se_diff,t_crit,ci_"
                  "low,ci_high,t,df,p,d_z,p_holm\n",
                  0) == 0);
  // One row per column some participant has in both conditions (one pair of conditions).
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == paired.size() + 1);
}

TEST_CASE("lessons as tasks: scenarios then lessons, a lesson cell is fly --lesson without --duration",
          "[unit]") {
  std::string b = kBase;
  b.replace(b.find("\"scenarios\": [\"paper-headon\"],"), 30,
            "\"scenarios\": [\"paper-headon\"], \"lessons\": [\"first-gates\", \"hover-and-hold\"],");
  const auto s = pav::study::loadStudy(write("lessons.json", b + ", \"duration\": 3}"), kSchema);
  REQUIRE(s.tasks() == 3);
  REQUIRE(s.cellCount() == 2 * 3 * 3 * 2);
  std::size_t lesson_cells = 0;
  for (std::size_t i = 0; i < s.cellCount(); ++i) {
    const auto c = s.cell(i);
    const auto& a = c.fly_args;
    const bool has_duration = std::find(a.begin(), a.end(), "--duration") != a.end();
    // The task index runs fastest after the seed: 0 the scenario, 1 and 2 the lessons.
    const std::size_t task = (i / 2) % 3;
    CHECK(c.scenario == task);
    if (task == 0) {
      CHECK(c.lesson.empty());
      CHECK(a[1] == "--scenario");
      CHECK(has_duration);
      continue;
    }
    ++lesson_cells;
    CHECK(c.lesson == (task == 1 ? "first-gates" : "hover-and-hold"));
    CHECK(a[1] == "--lesson");
    CHECK(a[2] == c.lesson_path);
    CHECK(fs::path(c.lesson_path).filename() == c.lesson + ".json");
    CHECK(c.scenario_name == (task == 1 ? "lesson-first-gates" : "lesson-hover"));
    CHECK(!has_duration);  // the lesson's own time
  }
  CHECK(lesson_cells == 2 * 3 * 2 * 2);
  // Lessons alone (no scenarios) are an experiment too.
  std::string only = kBase;
  only.replace(only.find("\"scenarios\": [\"paper-headon\"],"), 30, "\"lessons\": [\"corridor\"],");
  CHECK(pav::study::loadStudy(write("only.json", only + "}"), kSchema).cellCount() == 2 * 3 * 1 * 2);
}

TEST_CASE("a bad lesson in an experiment names the file, the field and the value", "[unit]") {
  const auto err = [](const std::string& name, const std::string& text) {
    try {
      (void)pav::study::loadStudy(write(name, text), kSchema);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string b = kBase;
  const auto with = [&](const std::string& lessons) {
    std::string t = b;
    t.replace(t.find("\"scenarios\": [\"paper-headon\"],"), 30, "\"lessons\": " + lessons + ",");
    return t + "}";
  };
  auto m = err("unknown.json", with("[\"no-such-lesson\"]"));
  CHECK_THAT(m, Catch::Contains("unknown.json") && Catch::Contains("lessons[0]") &&
                    Catch::Contains("no-such-lesson") && Catch::Contains("built-in"));
  m = err("twice.json", with("[\"corridor\", \"corridor\"]"));
  CHECK_THAT(m, Catch::Contains("lessons[1]") && Catch::Contains("listed twice"));
  m = err("path.json", with("[\"lessons/missing.json\"]"));
  CHECK_THAT(m, Catch::Contains("lessons[0]") && Catch::Contains("no such file"));
  // downtown-traffic-no-assist forces the assist off: conditions b and c fly with it.
  m = err("forced.json", with("[\"downtown-traffic-no-assist\"]"));
  CHECK_THAT(m, Catch::Contains("forced.json") && Catch::Contains("conditions[1].assist") &&
                    Catch::Contains("forces it off"));
  // Neither scenarios nor lessons.
  std::string none = kBase;
  none.replace(none.find("\"scenarios\": [\"paper-headon\"],"), 30, "");
  m = err("none.json", none + "}");
  CHECK_THAT(m, Catch::Contains("none.json") && Catch::Contains("scenarios"));
  // A lesson file that is not a lesson.
  const auto notlesson = write("notlesson.json", "{\"format\": \"pavtrainer-lesson\", \"name\": 3}");
  m = err("notlesson-exp.json", with("[\"" + notlesson + "\"]"));
  CHECK_THAT(m, Catch::Contains("lessons[0]") && Catch::Contains("notlesson.json"));
}

TEST_CASE("cellPath: a cell's result in the results folder, six digits, the one layout", "[unit]") {
  using pav::study::CellFormat;
  using pav::study::cellPath;
  using pav::study::StudyKind;
  CHECK(cellPath(StudyKind::kExperiment, 0) == "sessions/cell-000000.json.zst");  // compressed by default
  CHECK(cellPath(StudyKind::kExperiment, 12, CellFormat::kZstd) == "sessions/cell-000012.json.zst");
  CHECK(cellPath(StudyKind::kExperiment, 12, CellFormat::kPlain) == "sessions/cell-000012.json");
  CHECK(cellPath(StudyKind::kSafety, 999999) == "safety/cell-999999.txt");
  CHECK(cellPath(StudyKind::kSafety, 1000000, CellFormat::kPlain) == "safety/cell-1000000.txt");
}

TEST_CASE("existingCellPath: a cell's session in either format, the one asked for when both are there",
          "[unit]") {
  using pav::study::CellFormat;
  using pav::study::existingCellPath;
  using pav::study::StudyKind;
  const auto d = fs::temp_directory_path() / ("pav_cell_path_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "sessions");
  const std::string dir = d.string();
  const auto touch = [&](const char* rel) { std::ofstream(d / rel) << "x"; };
  // Neither: the name it will be written under.
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3) == "sessions/cell-000003.json.zst");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3, CellFormat::kPlain) == "sessions/cell-000003.json");
  // Only the plain one (a study begun with --plain, resumed without): found whatever is asked.
  touch("sessions/cell-000003.json");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3) == "sessions/cell-000003.json");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3, CellFormat::kPlain) == "sessions/cell-000003.json");
  touch("sessions/cell-000004.json.zst");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 4, CellFormat::kPlain) ==
        "sessions/cell-000004.json.zst");
  // Both: the one asked for.
  touch("sessions/cell-000003.json.zst");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3) == "sessions/cell-000003.json.zst");
  CHECK(existingCellPath(dir, StudyKind::kExperiment, 3, CellFormat::kPlain) == "sessions/cell-000003.json");
  CHECK(existingCellPath(dir, StudyKind::kSafety, 3) == "safety/cell-000003.txt");
  fs::remove_all(d);
}

TEST_CASE("parseUnsigned: an integer in [0, 2^64-1] or the option named", "[unit]") {
  using pav::study::parseUnsigned;
  CHECK(parseUnsigned("--seed", "0") == 0);
  CHECK(parseUnsigned("--seed", "18446744073709551615") == 18446744073709551615ull);
  for (const char* bad : {"", "-1", "+1", "1e3", "18446744073709551616", "7 "})
    CHECK_THROWS_WITH(parseUnsigned("--seed", bad), Catch::Contains("--seed"));
}

TEST_CASE("the experiment's tlx: --tlx on every cell, or on the last of each participant's block", "[unit]") {
  const std::string b = kBase;
  const auto every =
      pav::study::loadStudy(write("tlx.json", b + R"(, "tlx": {"ask": "weighted"}})"), kSchema);
  const auto block =
      pav::study::loadStudy(write("tlxb.json", b + R"(, "tlx": {"ask": "raw", "after": "block"}})"), kSchema);
  std::size_t asked = 0;
  for (std::size_t i = 0; i < every.cellCount(); ++i) {
    const auto has = [](const pav::study::Cell& c, const char* v) {
      const auto& a = c.fly_args;
      const auto at = std::find(a.begin(), a.end(), "--tlx");
      return at != a.end() && at + 1 != a.end() && *(at + 1) == v;
    };
    CHECK(has(every.cell(i), "weighted"));
    const auto c = block.cell(i);
    // A block: one participant's cells in one condition (its scenarios x seeds, here 1 x 2): the second seed.
    CHECK(has(c, "raw") == (c.seed_index == 1));
    asked += has(c, "raw");
  }
  CHECK(asked == 2 * 3);  // participants x conditions
  CHECK_THAT(message(write("tlxbad.json", b + R"(, "tlx": {"ask": "sometimes"}})")), Catch::Contains("tlx"));
}

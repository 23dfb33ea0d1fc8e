// pavtrainer batch and analyze DIR (docs/studies.md), through the real executable: a cell is the
// bytes of its fly command line; --jobs 2 gives the bytes of the cells run one by one; a study resumes;
// another experiment's folder and bad input are refused (exit 2, nothing overwritten); the safety suite as
// cells gives `pavtrainer safety`'s table.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trainer/cli/run_cli.hpp"
#include "trainer/study/index.hpp"

namespace {
namespace fs = std::filesystem;

using Run = pav::test::CliRun;
using pav::test::slurp;

const fs::path& dir() {
  static const fs::path d = pav::test::processFolder("pav_batch_test");
  return d;
}

std::string at(const std::string& name) {
  return (dir() / name).string();
}

// Runs the executable in dir() with a fixed SOURCE_DATE_EPOCH (the header's created_utc), so bytes compare.
Run run(const std::string& args, const std::string& env = "") {
  return pav::test::runCli(dir(), args, env);
}

const std::string kTiny = PAV_SOURCE_DIR "/assets/studies/tiny.json";

// Every regular file under d, relative path -> bytes (the index excepted: it holds wall-clock timings).
std::map<std::string, std::string> files(const std::string& d, const std::string& under) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(d) / under))
    if (e.is_regular_file()) m[fs::relative(e.path(), d).string()] = slurp(e.path().string());
  return m;
}

}  // namespace

TEST_CASE("batch: a cell is its fly command line's bytes, --jobs 2 the cells' one by one, a rerun skips",
          "[functional]") {
  // Catch runs this body once per section: each pass starts from fresh folders.
  for (const char* d : {"one", "two", "k", "fly"}) fs::remove_all(at(d));
  const auto count = run("batch " + kTiny + " --print-count");
  REQUIRE(count.status == 0);
  REQUIRE(count.out == "4\n");
  // One by one, as an array's tasks would (the index from SLURM_ARRAY_TASK_ID for one of them).
  for (int i = 0; i < 4; ++i) {
    const auto r = i == 2 ? run("batch " + kTiny + " --out one", "SLURM_ARRAY_TASK_ID=2")
                          : run("batch " + kTiny + " --out one --index " + std::to_string(i));
    INFO(r.err);
    REQUIRE(r.status == 0);
  }
  const auto k =
      run("batch tiny --out k", "JOB_COMPLETION_INDEX=3");  // a built-in name, the Kubernetes index
  REQUIRE(k.status == 0);
  CHECK(slurp(at("k/sessions/cell-000003.json.zst")) == slurp(at("one/sessions/cell-000003.json.zst")));
  const auto all = run("batch " + kTiny + " --out two --jobs 2");
  INFO(all.err);
  REQUIRE(all.status == 0);
  CHECK_THAT(all.out, Catch::Contains("4 run, 0 skipped, 0 failed"));
  const auto a = files(at("one"), "sessions"), b = files(at("two"), "sessions");
  REQUIRE(a.size() == 4);
  CHECK(a == b);
  CHECK(files(at("one"), "pilots") == files(at("two"), "pilots"));
  CHECK(slurp(at("one/study.json")).find("\"experiment_hash\"") != std::string::npos);

  SECTION("the cell's session is what `pavtrainer fly` writes for its command line") {
    const auto cmd = run("batch " + kTiny + " --out one --index 1 --print-command");
    REQUIRE(cmd.status == 0);
    const auto p = cmd.out.find(" pavtrainer ");
    REQUIRE(p != std::string::npos);
    fs::create_directories(at("fly/sessions"));
    fs::copy(at("one/pilots"), at("fly/pilots"));
    const std::string args = cmd.out.substr(p + 12, cmd.out.size() - p - 13);
    const int rc = std::system(("cd " + at("fly") + " && SOURCE_DATE_EPOCH=1765000000 " + PAV_TRAINER_EXE +
                                " " + args + " >/dev/null")
                                   .c_str());
    REQUIRE(rc == 0);
    CHECK(slurp(at("fly/sessions/cell-000001.json.zst")) == a.at("sessions/cell-000001.json.zst"));
    CHECK_THAT(pav::test::sessionText(at("one/sessions/cell-000001.json.zst")),
               Catch::Contains("\"config_hash\""));
  }
  SECTION("the index: one row per cell, done, with the metrics") {
    pav::study::StudyIndex index(at("two/study.sqlite"), {});
    const auto rows = index.cells();
    REQUIRE(rows.size() == 4);
    for (const auto& r : rows) {
      CHECK(r.status == "done");
      CHECK(r.config_hash.size() == 16);
      CHECK(r.wall_s > 0.0);
    }
    CHECK(rows[0].participant == "P01");
    CHECK(rows[2].participant == "P02");
  }
  SECTION("a rerun skips every cell and changes nothing; a lost cell is flown again, the same bytes") {
    const auto again = run("batch " + kTiny + " --out two --jobs 2");
    REQUIRE(again.status == 0);
    CHECK_THAT(again.out, Catch::Contains("0 run, 4 skipped"));
    CHECK(files(at("two"), "sessions") == a);
    // Preempted: the session is gone and its journal is left; the study resumes with only that cell.
    fs::rename(at("two/sessions/cell-000002.json.zst"), at("two/sessions/cell-000002.json.zst.journal"));
    const auto resume = run("batch " + kTiny + " --out two --jobs 2");
    INFO(resume.err);
    REQUIRE(resume.status == 0);
    CHECK_THAT(resume.out, Catch::Contains("1 run, 3 skipped"));
    CHECK(files(at("two"), "sessions") == a);
  }
  SECTION("analyze DIR: the per-condition table, the within-subject comparison, tidy CSVs") {
    const auto r = run("analyze two --paired-csv paired.csv --long long.csv --json an.json");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.out, Catch::Contains("4 of 4 cells flown") && Catch::Contains("assist-off") &&
                          Catch::Contains("assist-on") && Catch::Contains("within-subject"));
    const auto paired = slurp(at("paired.csv"));
    CHECK(paired.rfind("metric,unit,condition_a,condition_b,n,", 0) == 0);
    CHECK_THAT(paired, Catch::Contains(",assist-off,assist-on,2,"));
    const auto longcsv = slurp(at("long.csv"));
    CHECK(
        longcsv.rfind(
            "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit\n",
            0) == 0);
    // Cell 1 is P01's second condition (Williams row 0: off, on): its order position is 1.
    CHECK_THAT(longcsv,
               Catch::Contains("sessions/cell-000001.json.zst,P01,assist-on,1,paper,none,paper-headon,1,1,"));
    CHECK_THAT(slurp(at("an.json")), Catch::Contains("\"paired\""));
  }
}

TEST_CASE("batch refuses bad input with exit 2, naming it, and overwrites nothing", "[functional]") {
  REQUIRE(run("batch " + kTiny + " --out keep --index 0").status == 0);
  const auto before = files(at("keep"), "");
  const auto check = [&](const Run& r, const std::string& needle) {
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains(needle));
    auto now = files(at("keep"), "");
    now.erase("study.sqlite-wal");
    now.erase("study.sqlite-shm");
    auto then = before;
    then.erase("study.sqlite-wal");
    then.erase("study.sqlite-shm");
    CHECK(now.size() == then.size());
    for (const auto& [k, v] : then)
      if (k.rfind("study.sqlite", 0) != 0) CHECK(now[k] == v);
  };
  check(run("batch " + kTiny + " --out keep --index 4"), "out of range");
  check(run("batch " + kTiny + " --out keep", "SLURM_ARRAY_TASK_ID=99"), "SLURM_ARRAY_TASK_ID");
  check(run("batch " + kTiny + " --out keep --index -1"), "--index");
  check(run("batch " + kTiny + " --out keep --jobs 0"), "--jobs");
  check(run("batch " + kTiny + " --out keep"), "--index");
  // Another experiment (the same one, a second longer): its folder is refused.
  std::string other = slurp(kTiny);
  other.replace(other.find("\"duration\": 3"), 13, "\"duration\": 4");
  std::ofstream(at("other.json")) << other;
  check(run("batch other.json --out keep --index 0"), "another experiment");
  check(run("batch other.json --out keep --jobs 2"), "another experiment");
  std::ofstream(at("broken.json"))
      << "{\"format\": \"pavtrainer-experiment\", \"format_version\": 1, \"name\": \"x y\"}";
  check(run("batch broken.json --out keep --index 0"), "broken.json");
  check(run("batch missing.json --out keep --index 0"), "missing.json");
  // A folder with files that is not a results folder.
  fs::create_directories(at("notes"));
  std::ofstream(at("notes/todo.txt")) << "mine\n";
  const auto r = run("batch " + kTiny + " --out notes --index 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("no study.json"));
  CHECK(slurp(at("notes/todo.txt")) == "mine\n");
  CHECK(!fs::exists(at("notes/sessions")));
}

TEST_CASE("batch --suite safety: the cells' table is pavtrainer safety's for the same count and seed",
          "[functional]") {
  const auto direct = run("safety --count 4 --seed 9 --mode paper");
  REQUIRE(direct.status == 0);
  const auto b = run("batch --suite safety --count 4 --seed 9 --mode paper --out suite --jobs 2");
  INFO(b.err);
  REQUIRE(b.status == 0);
  CHECK_THAT(b.out, Catch::Contains("8 run"));
  const auto t = run("analyze suite");
  INFO(t.err);
  REQUIRE(t.status == 0);
  CHECK(t.out == direct.out);
  // One more cell by index is skipped (done), and a safety folder of another seed is refused.
  CHECK_THAT(run("batch --suite safety --count 4 --seed 9 --mode paper --out suite --index 3").out,
             Catch::Contains("skipped"));
  const auto other = run("batch --suite safety --count 4 --seed 10 --mode paper --out suite --index 0");
  CHECK(other.status == 2);
  CHECK_THAT(other.err, Catch::Contains("another experiment"));
}

TEST_CASE(
    "batch --suite safety --pilot both: the simulated participants' cells, analyze as pavtrainer safety",
    "[functional]") {
  const std::string suite = " --count 2 --seed 9 --mode paper --pilot both --participants operators-airway";
  const auto direct = run("safety" + suite);
  REQUIRE(direct.status == 0);
  CHECK_THAT(direct.out, Catch::Contains("op:paper"));
  const auto b = run("batch --suite safety" + suite + " --out psuite --jobs 2");
  INFO(b.err);
  REQUIRE(b.status == 0);
  CHECK_THAT(b.out, Catch::Contains("8 run"));  // 2 encounters x off, paper, op:off, op:paper
  const auto t = run("analyze psuite");
  INFO(t.err);
  REQUIRE(t.status == 0);
  CHECK(t.out == direct.out);
  // The careless suite of the same count and seed is another study.
  CHECK(run("batch --suite safety --count 2 --seed 9 --mode paper --out psuite --index 0").status == 2);
}

TEST_CASE("batch --slurm writes an sbatch array script of every cell", "[functional]") {
  const auto r = run("batch " + kTiny + " --out sl --slurm");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto text = slurp(at("sl/batch.sbatch"));
  CHECK_THAT(
      text, Catch::Contains("#SBATCH --array=0-3") && Catch::Contains(" batch ") && Catch::Contains("--out"));
  CHECK(fs::exists(at("sl/study.json")));
}

TEST_CASE(
    "batch with lessons: a lesson cell is `fly --lesson NAME`'s bytes, its result in the index and analyze",
    "[functional]") {
  for (const char* d : {"les", "les-fly"}) fs::remove_all(at(d));
  std::ofstream(at("lessons.json")) << R"({"format": "pavtrainer-experiment", "format_version": 1,
    "name": "lessons-t", "duration": 3, "order": "fixed",
    "conditions": [{"name": "assist-off", "assist": false}, {"name": "assist-on"}],
    "scenarios": ["paper-headon"], "lessons": ["first-gates"],
    "participants": [{"id": "P01", "script": "operators-airway", "model": "typical", "seed": 7}]})";
  REQUIRE(run("batch lessons.json --print-count").out == "4\n");
  const auto all = run("batch lessons.json --out les --jobs 2");
  INFO(all.err);
  REQUIRE(all.status == 0);
  // Cell 1: P01, assist-off, the lesson (cells: condition, then task; one seed).
  const auto cmd = run("batch lessons.json --out les --index 1 --print-command");
  REQUIRE(cmd.status == 0);
  auto p = cmd.out.find(" pavtrainer ");
  REQUIRE(p != std::string::npos);
  std::string args = cmd.out.substr(p + 12, cmd.out.size() - p - 13);
  // The lesson by its built-in name, as a trainee would fly it.
  const auto l = args.find("'--lesson' '");
  REQUIRE(l != std::string::npos);
  const auto e = args.find('\'', l + 12);
  args.replace(l, e + 1 - l, "'--lesson' 'first-gates'");
  CHECK_THAT(args, !Catch::Contains("--duration") && !Catch::Contains("--scenario"));
  fs::create_directories(at("les-fly/sessions"));
  fs::copy(at("les/pilots"), at("les-fly/pilots"));
  const int rc = std::system(("cd " + at("les-fly") + " && SOURCE_DATE_EPOCH=1765000000 " + PAV_TRAINER_EXE +
                              " " + args + " >/dev/null")
                                 .c_str());
  // A trainee's fly --lesson exits 3 when the lesson is failed (docs/lessons.md); the cell itself exits 0.
  const bool failed = !nlohmann::json::parse(pav::test::sessionText(
      at("les/sessions/cell-000001.json.zst")))["summary"]["lesson"]["passed"]
                           .get<bool>();
  REQUIRE(WEXITSTATUS(rc) == (failed ? 3 : 0));
  const auto cell = slurp(at("les/sessions/cell-000001.json.zst"));
  CHECK(slurp(at("les-fly/sessions/cell-000001.json.zst")) == cell);
  CHECK_THAT(pav::test::sessionText(at("les/sessions/cell-000001.json.zst")),
             Catch::Contains("\"lesson\"") && Catch::Contains("first-gates"));
  // The index: the lesson cells carry the lesson and its verdict; the scenario cells none.
  const auto rows = pav::study::StudyIndex::readCells(at("les/study.sqlite"));
  REQUIRE(rows.size() == 4);
  for (const auto& r : rows) {
    CHECK(r.status == "done");
    if (r.cell % 2 == 0) {
      CHECK(r.lesson.empty());
      CHECK(!r.lesson_passed);
      CHECK(!r.lesson_score);
    } else {
      CHECK(r.lesson == "first-gates");
      CHECK(r.scenario == "lesson-first-gates");
      REQUIRE(r.lesson_passed);
      REQUIRE(r.lesson_score);
      CHECK(r.lesson_max_score.value_or(0) > 0);
      CHECK(*r.lesson_score >= 0);
      CHECK(*r.lesson_score <= *r.lesson_max_score);
    }
  }
  // The verdict is the session's own (its summary, written by fly).
  const bool passed = cell.find("\"passed\": true") != std::string::npos;
  CHECK(*rows[1].lesson_passed == passed);
  // analyze: per condition and lesson, the pass rate and the points; tidy rows in --long.
  const auto an = run("analyze les --long les-long.csv --json les.json");
  INFO(an.err);
  REQUIRE(an.status == 0);
  CHECK_THAT(an.out,
             Catch::Contains("lessons") && Catch::Contains("first-gates") && Catch::Contains("pass rate"));
  const auto longcsv = slurp(at("les-long.csv"));
  CHECK_THAT(longcsv, Catch::Contains(",lesson_passed,") && Catch::Contains(",lesson_score,"));
  CHECK_THAT(slurp(at("les.json")), Catch::Contains("\"lessons\"") && Catch::Contains("\"pass_rate\""));
  // A lesson the data folder does not have: exit 2, naming the file, the field and the value.
  std::string bad = slurp(at("lessons.json"));
  bad.replace(bad.find("\"first-gates\""), 13, "\"no-such-one\"");
  std::ofstream(at("badlesson.json")) << bad;
  const auto r = run("batch badlesson.json --out les-bad --index 0");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("badlesson.json") && Catch::Contains("lessons[0]") &&
                        Catch::Contains("no-such-one"));
  CHECK(!fs::exists(at("les-bad")));
}

TEST_CASE("batch --slurm: resources, several cells per task under MaxArraySize, logs %A_%a, the data folder",
          "[functional]") {
  for (const char* d : {"sl2", "sl3", "sl4"}) fs::remove_all(at(d));
  const auto r = run("batch " + kTiny +
                     " --out sl2 --slurm --time 0:30:00 --mem 2G --partition short --account lab-1 "
                     "--cells-per-task 3 --array-throttle 2");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto text = slurp(at("sl2/batch.sbatch"));
  CHECK_THAT(text,
             Catch::Contains("#SBATCH --array=0-1%2\n") && Catch::Contains("#SBATCH --time=0:30:00\n") &&
                 Catch::Contains("#SBATCH --mem=2G\n") && Catch::Contains("#SBATCH --partition=short\n") &&
                 Catch::Contains("#SBATCH --account=lab-1\n") && Catch::Contains("/task-%A_%a.out\"\n") &&
                 Catch::Contains("/task-%A_%a.err\"\n") && Catch::Contains("export PAVTRAINER_DATA='") &&
                 Catch::Contains("first=$(( SLURM_ARRAY_TASK_ID * 3 ))"));
  // Task 1 as Slurm runs it: the cells 3 .. 5 of a 4-cell study, i.e. cell 3 alone.
  const int rc = std::system(("cd " + dir().string() +
                              " && SOURCE_DATE_EPOCH=1765000000 SLURM_ARRAY_TASK_ID=1 bash sl2/batch.sbatch "
                              ">/dev/null 2>&1")
                                 .c_str());
  CHECK(rc == 0);
  CHECK(fs::exists(at("sl2/sessions/cell-000003.json.zst")));
  CHECK(!fs::exists(at("sl2/sessions/cell-000000.json.zst")));
  // The 1000-encounter safety suite (3000 cells): 3 cells a task, 1000 tasks, under MaxArraySize 1001.
  const auto s = run("batch --suite safety --count 1000 --out sl3 --slurm");
  INFO(s.err);
  REQUIRE(s.status == 0);
  CHECK_THAT(slurp(at("sl3/batch.sbatch")),
             Catch::Contains("#SBATCH --array=0-999\n") && Catch::Contains("SLURM_ARRAY_TASK_ID * 3 ))"));
  // A value sbatch would misread, or a shell would run, is refused: exit 2, nothing written.
  const auto bad = run("batch " + kTiny + " --out sl4 --slurm --time '1:00;touch x' ");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("--time"));
  CHECK(!fs::exists(at("sl4/batch.sbatch")));
  CHECK(!fs::exists(at("sl4")));  // refused before the results folder is made
  // A folder with a space and a %: the resources as given, the log paths quoted with % doubled.
  fs::remove_all(at("sl 5%"));
  const auto odd = run("batch " + kTiny + " --out 'sl 5%' --slurm --time 1:00:00 --cells-per-task 2");
  INFO(odd.err);
  REQUIRE(odd.status == 0);
  const std::string logs = fs::absolute(at("sl 5%%")).string() + "/logs";
  CHECK_THAT(slurp(at("sl 5%/batch.sbatch")),
             Catch::Contains("#SBATCH --time=1:00:00\n") && Catch::Contains("#SBATCH --array=0-1\n") &&
                 Catch::Contains("#SBATCH --output=\"" + logs + "/task-%A_%a.out\"\n"));
}

TEST_CASE("batch --pilot-run: a few cells, then the metrics that do not vary named as warnings",
          "[functional]") {
  fs::remove_all(at("pilot"));
  const auto r = run("batch " + kTiny + " --out pilot --pilot-run 2");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("pilot run    4 sessions"));
  // 3 s of paper-headon never reach the cube: no collision in any condition, a floor effect.
  CHECK_THAT(r.err, Catch::Contains("warning: sensitivity: collisions: constant"));
  // The pilot's cells are the study's: the full run skips them.
  const auto all = run("batch " + kTiny + " --out pilot --jobs 2");
  CHECK_THAT(all.out, Catch::Contains("0 run, 4 skipped"));
  // analyze says the same; the index holds every column analyze has (the cue statistics too, NULL here).
  const auto an = run("analyze pilot --csv wide.csv --contrasts all");
  REQUIRE(an.status == 0);
  CHECK_THAT(an.out, Catch::Contains("warning: sensitivity: collisions") &&
                         Catch::Contains("C1 = assist-off") && Catch::Contains("p_holm") &&
                         Catch::Contains("assist-on - assist-off"));
  CHECK(slurp(at("wide.csv")).find(",assist,assist_mode,haptics,task,seed,position,") != std::string::npos);
  const int rc = std::system(("sqlite3 " + at("pilot/study.sqlite") +
                              " \"SELECT COUNT(*) FROM metrics WHERE metric IN ('cue_sign_reversals', "
                              "'gates_passed', 'min_separation')\" > " +
                              at("pilot.count"))
                                 .c_str());
  REQUIRE(rc == 0);
  CHECK(slurp(at("pilot.count")) == "12\n");
  // The report leads with the paired comparison and the same warnings.
  const auto rep = run("report pilot --out pilot-report");
  REQUIRE(rep.status == 0);
  const auto page = slurp(at("pilot-report/index.html"));
  CHECK_THAT(page, Catch::Contains("id=\"paired\"") &&
                       Catch::Contains("data-chart=\"paired-min_separation\"") &&
                       Catch::Contains("id=\"sensitivity\""));
  CHECK(page.find("id=\"paired\"") < page.find("id=\"conditions\""));
  // The cells came from the index (no frame parsed); the numbers are those of the frames: the same folder
  // without its index gives the same comparison and per-condition sections, byte for byte.
  CHECK_THAT(page, Catch::Contains("4 sessions (4 of them from the study index"));
  fs::remove_all(at("pilot-noindex"));
  fs::copy(at("pilot"), at("pilot-noindex"), fs::copy_options::recursive);
  for (const char* f : {"study.sqlite", "study.sqlite-wal", "study.sqlite-shm"})
    fs::remove(at("pilot-noindex/") + f);
  REQUIRE(run("report pilot-noindex --out pilot-report2").status == 0);
  const auto page2 = slurp(at("pilot-report2/index.html"));
  CHECK_THAT(page2, Catch::Contains("4 sessions (0 of them from the study index"));
  const auto section = [](const std::string& p) {
    const auto a = p.find("id=\"paired\""), b = p.find("id=\"sessions\"");
    return a == std::string::npos || b == std::string::npos ? std::string() : p.substr(a, b - a);
  };
  CHECK(!section(page).empty());
  CHECK(section(page) == section(page2));
  // analyze too: the index's columns are the frames' (the wide CSV the same but for the folder's name).
  REQUIRE(run("analyze pilot-noindex --csv wide2.csv").status == 0);
  std::string wide2 = slurp(at("wide2.csv"));
  for (std::size_t k; (k = wide2.find("pilot-noindex/")) != std::string::npos;)
    wide2.replace(k, 14, "pilot/");
  CHECK(wide2 == slurp(at("wide.csv")));
  // A named contrast that names no two conditions: exit 2, naming it.
  const auto bad = run("analyze pilot --contrast assist-on-nothing");
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("--contrast") && Catch::Contains("assist-on-nothing"));
}

TEST_CASE("a study with the NASA-TLX: the simulated participants answer it, analyze has its columns",
          "[functional]") {
  for (const char* d : {"tlx1", "tlx2"}) fs::remove_all(at(d));
  std::string tiny = slurp(kTiny);
  tiny.replace(tiny.find("\"duration\": 3,"), 14, "\"duration\": 3, \"tlx\": {\"ask\": \"weighted\"},");
  { std::ofstream(at("tlx.json")) << tiny; }
  const auto one = run("batch tlx.json --out tlx1 --jobs 1"), two = run("batch tlx.json --out tlx2 --jobs 2");
  INFO(one.out << one.err << two.err);
  REQUIRE(one.status == 0);
  REQUIRE(two.status == 0);
  // Deterministic: the same sessions, tlx blocks included, whatever the scheduling.
  CHECK(files(at("tlx1"), "sessions") == files(at("tlx2"), "sessions"));
  const auto session =
      nlohmann::json::parse(pav::test::sessionText(at("tlx1") + "/sessions/cell-000000.json.zst"));
  REQUIRE(session.contains("tlx"));
  const auto& t = session["tlx"];
  CHECK(t["source"] == "model");
  double sum = 0;
  int weights = 0;
  for (const auto& [k, v] : t["ratings"].items()) {
    CHECK(v.get<int>() % 5 == 0);
    sum += v.get<double>();
    weights += t["weights"][k].get<int>();
  }
  CHECK(weights == 15);
  CHECK(t["raw"].get<double>() == Approx(sum / 6));
  // analyze: the TLX columns beside the metrics, in the wide and the tidy CSVs and the paired comparison.
  const auto an = run("analyze tlx1 --csv tlx-wide.csv --long tlx-long.csv --paired-csv tlx-paired.csv");
  INFO(an.out << an.err);
  REQUIRE(an.status == 0);
  CHECK_THAT(an.out, Catch::Contains("tlx_raw"));
  const std::string wide = slurp(at("tlx-wide.csv"));
  for (const char* c : {"tlx_raw", "tlx_weighted", "tlx_mental", "tlx_frustration"})
    CHECK_THAT(wide, Catch::Contains(c));
  CHECK_THAT(slurp(at("tlx-long.csv")), Catch::Contains(",tlx_weighted,"));
  CHECK_THAT(slurp(at("tlx-paired.csv")), Catch::Contains("tlx_raw"));
}

TEST_CASE("a study with SAGAT probes: the simulated participants answer them, analyze has their columns",
          "[functional]") {
  fs::remove_all(at("sagat1"));
  std::string tiny = slurp(kTiny);
  tiny.replace(tiny.find("\"duration\": 3,"), 14,
               "\"duration\": 3, \"sagat\": {\"random\": {\"count\": 2, \"min_s\": 0.5, \"max_s\": 2.5}},");
  { std::ofstream(at("sagat.json")) << tiny; }
  const auto one = run("batch sagat.json --out sagat1 --jobs 2");
  INFO(one.out << one.err);
  REQUIRE(one.status == 0);
  // Every cell's probes at the same two times for a participant and seed, whatever the condition (paired).
  std::map<std::string, std::vector<double>> times;
  for (int cell = 0; cell < 4; ++cell) {
    const auto s = nlohmann::json::parse(
        pav::test::sessionText(at("sagat1") + "/sessions/cell-00000" + std::to_string(cell) + ".json.zst"));
    REQUIRE(s.contains("sagat"));
    CHECK(s["sagat"]["source"] == "model");
    REQUIRE(s["sagat"]["probes"].size() == 2);
    std::vector<double> t;
    for (const auto& p : s["sagat"]["probes"]) {
      t.push_back(p["t"].get<double>());
      CHECK((t.back() >= 0.5 && t.back() <= 2.5 + 1.0 / 200));
      CHECK(p["items"].size() == 2);  // paper-headon: the obstacle and the altitude
    }
    const std::string who = s["header"]["participant"].get<std::string>();
    if (times.count(who)) CHECK(times[who] == t);
    times[who] = t;
  }
  CHECK(times.size() == 2);
  const auto an =
      run("analyze sagat1 --csv sagat-wide.csv --long sagat-long.csv --paired-csv sagat-paired.csv");
  INFO(an.out << an.err);
  REQUIRE(an.status == 0);
  CHECK_THAT(an.out, Catch::Contains("sagat_score"));
  CHECK_THAT(slurp(at("sagat-wide.csv")), Catch::Contains("sagat_obstacle"));
  CHECK_THAT(slurp(at("sagat-long.csv")), Catch::Contains(",sagat_score,"));
  CHECK_THAT(slurp(at("sagat-paired.csv")), Catch::Contains("sagat_score"));
  // A bad block: exit 2, naming the file, the field and the value, no folder.
  fs::remove_all(at("sagat-bad"));
  std::string bad = slurp(kTiny);
  bad.replace(bad.find("\"duration\": 3,"), 14, "\"duration\": 3, \"sagat\": {\"times_s\": [2, 1]},");
  { std::ofstream(at("sagat-bad.json")) << bad; }
  const auto refused = run("batch sagat-bad.json --out sagat-bad");
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err,
             Catch::Contains("sagat-bad.json: sagat.times_s[1] = 1: must be after the time before it"));
  CHECK_FALSE(fs::exists(at("sagat-bad")));
}

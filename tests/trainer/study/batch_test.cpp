// The batch orchestration (trainer/study/batch.hpp) called as a library, no pavtrainer binary: the tiny
// experiment through the process pool with 2 workers (its cells flown by a fly of the test's own), resumed;
// the safety suite as cells against one direct run of the suite, its simulated participants included.
#include "trainer/study/batch.hpp"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/study/index.hpp"

namespace {
namespace fs = std::filesystem;
using namespace pav;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("pav_study_batch_test." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

std::string after(const std::vector<std::string>& args, const std::string& option) {
  const auto it = std::find(args.begin(), args.end(), option);
  return it == args.end() || it + 1 == args.end() ? std::string() : *(it + 1);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t c; (c = text.find(sep, start)) != std::string::npos; start = c + 1)
    parts.push_back(text.substr(start, c - start));
  parts.push_back(text.substr(start));
  return parts;
}

// A cell's fly of the test's own: the cell's scenario for its duration with its seed, the cruise pilot, the
// header's study stamp from --study (what makes a cell "done" on a resume). Counts its flights in a file.
int testFly(const std::vector<std::string>& args, recordings::Summary* summary) {
  REQUIRE(args.front() == "fly");
  auto sc = recordings::loadScenario(after(args, "--scenario"));
  sc.duration_s = std::stod(after(args, "--duration"));
  sc.seed = std::stoull(after(args, "--seed"));
  input::CruisePilot pilot(sc.pilot, sc.vehicle);
  trainer::RecordedRequest rq;
  rq.scenario = sc;
  rq.pilot = &pilot;
  rq.record_path = after(args, "--record");  // relative: the results folder is the working directory
  rq.handle_signals = false;
  const auto st = split(after(args, "--study"), ':');
  rq.stamp.study = recordings::StudyStamp{st[0], st[1], st[3], std::stoull(st[2]), std::stoull(st[4])};
  const auto result = trainer::runRecorded(rq);
  *summary = result.session.summary;
  std::ofstream("flights.log", std::ios::app) << rq.record_path << "\n";
  return 0;
}

std::size_t lines(const fs::path& p) {
  std::ifstream in(p);
  return static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(in), {}, '\n'));
}

}  // namespace

TEST_CASE("runBatch: the tiny experiment through the pool with 2 workers, every cell once, then resumed",
          "[functional]") {
  const auto dir = scratch("tiny");
  study::BatchRequest rq;
  rq.experiment = PAV_SOURCE_DIR "/assets/studies/tiny.json";
  rq.out = dir.string();
  rq.jobs = 2;
  REQUIRE(study::runBatch(rq, testFly) == 0);
  const auto b = study::loadBatchStudy(rq);
  REQUIRE(b.cells == 4);
  for (std::size_t i = 0; i < b.cells; ++i) {
    const auto c = b.experiment->cell(i);
    CHECK(c.session == study::cellPath(study::StudyKind::kExperiment, i));
    const auto s = recordings::readSession((dir / c.session).string());
    REQUIRE(s.study);
    CHECK(s.study->config_hash == c.config_hash);
    CHECK(s.study->cell == i);
  }
  CHECK(lines(dir / "flights.log") == 4);
  const auto rows = study::StudyIndex::readCells((dir / "study.sqlite").string());
  REQUIRE(rows.size() == 4);
  for (const auto& r : rows) {
    CHECK(r.status == "done");
    CHECK(r.session == study::cellPath(study::StudyKind::kExperiment, static_cast<std::size_t>(r.cell)));
  }
  // Resumed: every cell is done for its configuration, nothing flies again; one cell by --index alike.
  REQUIRE(study::runBatch(rq, testFly) == 0);
  rq.jobs.reset();
  rq.index = "3";
  REQUIRE(study::runBatch(rq, testFly) == 0);
  CHECK(lines(dir / "flights.log") == 4);
  // A lost cell flies again, alone.
  fs::remove(dir / study::cellPath(study::StudyKind::kExperiment, 2));
  REQUIRE(study::runBatch(rq, testFly) == 0);  // --index 3: still done
  rq.index.clear();
  rq.jobs = 2;
  REQUIRE(study::runBatch(rq, testFly) == 0);
  CHECK(lines(dir / "flights.log") == 5);
}

TEST_CASE("runBatch: a study begun with --plain resumes compressed and back, a cell of either kind done once",
          "[functional]") {
  using study::CellFormat;
  const auto dir = scratch("kinds"), whole = scratch("kinds-plain");
  study::BatchRequest rq;
  rq.experiment = PAV_SOURCE_DIR "/assets/studies/tiny.json";
  rq.out = dir.string();
  rq.plain = true;
  for (const char* i : {"0", "1"}) {
    rq.index = i;
    REQUIRE(study::runBatch(rq, testFly) == 0);
  }
  const auto cell = [&](std::size_t i, CellFormat f) {
    return dir / study::cellPath(study::StudyKind::kExperiment, i, f);
  };
  CHECK(fs::exists(cell(0, CellFormat::kPlain)));
  CHECK(!fs::exists(cell(0, CellFormat::kZstd)));
  // Resumed without --plain: cells 0 and 1 are done as they are, 2 and 3 fly compressed.
  rq.plain = false;
  rq.index.clear();
  rq.jobs = 2;
  REQUIRE(study::runBatch(rq, testFly) == 0);
  CHECK(lines(dir / "flights.log") == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("cell " << i);
    CHECK(fs::exists(cell(i, i < 2 ? CellFormat::kPlain : CellFormat::kZstd)));
    CHECK(!fs::exists(cell(i, i < 2 ? CellFormat::kZstd : CellFormat::kPlain)));
  }
  // And with --plain again: nothing flies, nothing is rewritten.
  rq.plain = true;
  REQUIRE(study::runBatch(rq, testFly) == 0);
  CHECK(lines(dir / "flights.log") == 4);
  // The index names each cell's file as it is; the compressed cells hold what a plain study's cells hold.
  const auto rows = study::StudyIndex::readCells((dir / "study.sqlite").string());
  REQUIRE(rows.size() == 4);
  for (const auto& r : rows) {
    const auto i = static_cast<std::size_t>(r.cell);
    CHECK(r.session ==
          study::cellPath(study::StudyKind::kExperiment, i, i < 2 ? CellFormat::kPlain : CellFormat::kZstd));
  }
  rq.out = whole.string();
  REQUIRE(study::runBatch(rq, testFly) == 0);
  for (std::size_t i = 2; i < 4; ++i) {
    const auto a = recordings::readSession(cell(i, CellFormat::kZstd).string());
    const auto b = recordings::readSession(
        (whole / study::cellPath(study::StudyKind::kExperiment, i, CellFormat::kPlain)).string());
    REQUIRE(a.frames.size() == b.frames.size());  // (the headers differ in created_utc: compared without)
    for (std::size_t k = 0; k < a.frames.size(); ++k)
      REQUIRE(recordings::frameDifference(a.frames[k], b.frames[k]).empty());
    CHECK(a.summary.outcome == b.summary.outcome);
    CHECK(a.study->config_hash == b.study->config_hash);
  }
}

TEST_CASE("runBatch: the safety suite as cells, simulated participants flying, is one direct run's results",
          "[functional]") {
  const auto dir = scratch("suite");
  study::BatchRequest rq;
  rq.suite = "safety";
  rq.suite_options.count = 2;
  rq.suite_options.seed = "5";
  rq.suite_options.mode = "paper";
  rq.suite_options.pilot = "both";
  rq.out = dir.string();
  rq.jobs = 2;
  const auto fly = [](const std::vector<std::string>&, recordings::Summary*) -> int {
    FAIL("a safety cell flies without fly");
    return 1;
  };
  REQUIRE(study::runBatch(rq, fly) == 0);
  const auto b = study::loadBatchStudy(rq);
  REQUIRE(b.suite.conds.size() == 4);  // off, paper, op:off, op:paper
  REQUIRE(b.cells == 8);
  CHECK(b.canonical.find("\"pilot\":\"both\"") != std::string::npos);
  const auto direct =
      safety::runRange(b.suite.seed, 0, 2, b.suite.careless, b.suite.conds, {}, "", b.suite.participants);
  REQUIRE(direct.size() == 8);
  for (std::size_t i = 0; i < b.cells; ++i) {
    std::ifstream in(dir / study::cellPath(study::StudyKind::kSafety, i));
    std::string hash, line;
    REQUIRE(std::getline(in, hash));
    REQUIRE(std::getline(in, line));
    CHECK(line == safety::resultLine(direct[i]));
  }
  // Another pilot is another study: its folder is refused, nothing run.
  rq.suite_options.pilot = "careless";
  CHECK_THROWS_AS(study::runBatch(rq, fly), recordings::ConfigError);
}

// pavtrainer batch: a study's cells (docs/studies.md). --index I runs exactly one cell (the contract of Slurm
// job arrays, Kubernetes indexed Jobs and GNU parallel; SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX stand in
// for
// --index); --jobs N runs every cell here, N processes at a time (forked copies, each running one cell as
// --index);
// --print-count, --slurm. A cell is `pavtrainer fly` (runFlyCommandLine: the same parser and function) run in
// the results folder; its session's header carries the cell's configuration hash, so a cell already flown is
// skipped and a study resumes after a crash or a preemption.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "recordings/analysis.hpp"
#include "recordings/atomic_file.hpp"
#include "recordings/config_error.hpp"
#include "recordings/experiment.hpp"
#include "recordings/pilot_script.hpp"
#include "recordings/session_io.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/index.hpp"
#include "trainer/study/study.hpp"

namespace pav::cli {
namespace fs = std::filesystem;
using recordings::ConfigError;

namespace {

// --slurm's resources and layout (docs/studies.md, "On a cluster").
struct SlurmOptions {
  std::string time, mem, partition, account, data;
  std::size_t cells_per_task = 1, max_array_size = 1001;
  std::optional<std::size_t> throttle;  // --array ...%N: at most N tasks at once
};

struct BatchOptions {
  std::string experiment, out, index, slurm;
  bool slurm_given = false;
  std::optional<std::size_t> jobs;
  bool print_count = false, print_command = false;
  std::string suite;  // "safety"
  std::size_t count = 1000;
  std::string seed = "1", mode = "both";
  bool ablation = false;
  std::vector<std::string> sets;
  std::optional<std::size_t>
      pilot_run;  // --pilot-run N: N participants x every condition, first task and seed
  SlurmOptions slurm_opts;
};

std::string wallUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string hostName() {
  char b[256] = {};
  gethostname(b, sizeof b - 1);
  return b;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::uint64_t parseIndex(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || p != end)
    throw ConfigError("(command line)", option, text.substr(0, 40), "must be an integer >= 0");
  return v;
}

}  // namespace

// What the study is: an experiment file or the safety suite; its cells' count and identity.
struct BatchStudy {
  std::string kind, name, hash, canonical, source;
  std::optional<study::Study> experiment;
  std::optional<study::SafetyStudy> safety;
  std::vector<safety::Condition> conds;
  input::CarelessParams careless;
  std::size_t cells = 0;
};

namespace {

BatchStudy loadBatchStudy(const BatchOptions& o) {
  BatchStudy b;
  if (!o.suite.empty()) {
    if (o.suite != "safety") throw ConfigError("(command line)", "--suite", o.suite, "must be safety");
    if (!o.experiment.empty())
      throw ConfigError("(command line)", "EXPERIMENT", o.experiment,
                        "is not taken with --suite (one or the other)");
    if (o.count < 1 || o.count > 1000000)
      throw ConfigError("(command line)", "--count", std::to_string(o.count), "must be in [1, 1000000]");
    study::SafetyStudy s;
    s.count = o.count;
    s.seed = parseIndex("--seed", o.seed);
    s.mode = o.mode;
    s.ablation = o.ablation;
    s.overrides = o.sets;
    try {
      b.conds = safety::conditions(o.mode, o.ablation);
    } catch (const std::invalid_argument&) {
      throw ConfigError("(command line)", "--mode", o.mode, "must be paper, improved or both");
    }
    b.careless = recordings::loadPilotScript(trainer::resolveDataFile("--pilot script", "careless", "pilots"))
                     .careless;
    (void)safety::scenarioFor(safety::makeEncounter(s.seed, 0, b.careless), b.conds.front(), s.overrides);
    b.kind = "safety";
    b.name = "safety";
    b.canonical = s.canonical();
    b.hash = s.hash();
    b.source = "--suite safety";
    b.cells = s.count * b.conds.size();
    b.safety = s;
    return b;
  }
  if (o.experiment.empty())
    throw ConfigError("(command line)", "EXPERIMENT", "(missing)",
                      "is required: an experiment file, or --suite safety");
  if (!o.sets.empty() || o.ablation)
    throw ConfigError("(command line)", o.ablation ? "--ablation" : "--set", o.ablation ? "" : o.sets.front(),
                      "is for --suite safety (an experiment says its overrides in its conditions' \"set\")");
  const std::string path = trainer::resolveDataFile("EXPERIMENT", o.experiment, "studies");
  checkFiles({{"EXPERIMENT", path}}, {});
  const std::string schema = (trainer::dataDir().path / "schema" / "experiment-v1.schema.json").string();
  b.experiment = study::loadStudy(fs::absolute(path).string(), schema);
  b.kind = "experiment";
  b.name = b.experiment->experiment.name;
  b.canonical = b.experiment->experiment.canonical;
  b.hash = b.experiment->experiment.hash;
  b.source = fs::absolute(path).lexically_normal().string();
  b.cells = b.experiment->cellCount();
  return b;
}

std::string studyJson(const BatchStudy& b) {
  // The canonical experiment is JSON already; the rest is plain text without quotes or backslashes.
  return "{\n \"cells\": " + std::to_string(b.cells) + ",\n \"created_utc\": \"" + wallUtc() +
         "\",\n \"experiment\": " + b.canonical + ",\n \"experiment_hash\": \"" + b.hash +
         "\",\n \"experiment_path\": \"" + b.source +
         "\",\n \"format\": \"pavtrainer-study\",\n \"format_version\": 1,\n \"kind\": \"" + b.kind +
         "\",\n \"name\": \"" + b.name + "\"\n}\n";
}

// Makes DIR a results folder of this study, or checks that it is one: another study's folder, or a folder
// that is not a results folder, is refused before anything is written.
void prepareFolder(const BatchStudy& b, const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  const fs::path marker = d / "study.json";
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw ConfigError("(command line)", "--out", dir, "is not a folder");
  if (fs::exists(marker, ec)) {
    const auto seen = recordings::readStudyFolder(dir);
    const std::string& hash = seen.experiment_hash;
    const std::string& name = seen.name;
    if (hash != b.hash) {
      throw ConfigError(marker.string(), "experiment_hash", hash,
                        "this results folder holds another experiment (\"" + name + "\"; given: \"" + b.name +
                            "\", hash " + b.hash + "): nothing was run or overwritten; use another --out");
    }
    return;
  }
  // What cells starting at the same moment may have made already (the array's tasks race to make the folder).
  const auto ours = [](const std::string& n) {
    return n.rfind(".study.json.", 0) == 0 || n.rfind("study.sqlite", 0) == 0 || n == "sessions" ||
           n == "pilots" || n == "safety" || n == "logs";
  };
  bool foreign = false;
  if (fs::is_directory(d, ec))
    for (const auto& e : fs::directory_iterator(d, ec))
      foreign = foreign || !ours(e.path().filename().string());
  if (foreign) {
    throw ConfigError("(command line)", "--out", dir,
                      "is a folder with files but no study.json: not a results folder; nothing was written");
  }
  fs::create_directories(d);
  // Created once, by whichever cell comes first: link() of a complete temporary file fails if another did.
  const std::string tmp = (d / (".study.json." + std::to_string(getpid()))).string();
  recordings::writeFileAtomically(tmp, studyJson(b));
  const int rc = link(tmp.c_str(), marker.c_str());
  const int err = errno;
  fs::remove(tmp, ec);
  if (rc != 0 && err != EEXIST) throw std::runtime_error(marker.string() + ": " + std::strerror(err));
  if (rc != 0) prepareFolder(b, dir);  // another cell made it first: check it is ours
}

std::map<std::string, std::string> indexMeta(const BatchStudy& b) {
  return {
      {"format", "pavtrainer-study"}, {"format_version", "1"},           {"kind", b.kind}, {"name", b.name},
      {"experiment_hash", b.hash},    {"cells", std::to_string(b.cells)}};
}

// The header of a session, without reading its frames.
struct HeaderSeen {};
struct HeaderReader final : recordings::SessionVisitor {
  void header(const recordings::Session& h) override {
    session = h;
    throw HeaderSeen{};
  }
  void frame(const recordings::Frame&) override {}
  void event(const recordings::Event&) override {}
  recordings::Session session;
};

enum class Existing { kNone, kSame };

// Whether the cell's result exists for this configuration; another configuration's is refused (exit 2).
Existing existingResult(const std::string& dir, const std::string& rel, const std::string& config_hash,
                        bool safety) {
  const std::string path = (fs::path(dir) / rel).string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Existing::kNone;
  std::string seen;
  if (safety) {
    const std::string text = readText(path);
    seen = text.substr(0, text.find('\n'));
  } else {
    HeaderReader r;
    try {
      recordings::readSession(path, r);
    } catch (const HeaderSeen&) {
    }
    seen = r.session.study ? r.session.study->config_hash : std::string("(none)");
  }
  if (seen == config_hash) return Existing::kSame;
  throw ConfigError(
      path, safety ? "line 1 (config hash)" : "header.study.config_hash", seen,
      "was made with another configuration of this cell (" + config_hash +
          " now: a scenario or pilot file changed?); nothing was overwritten (move it away to re-run)");
}

struct CellPlan {
  std::size_t index = 0;
  std::string rel, config_hash;  // the result's path in DIR, and the hash
};

CellPlan planCell(const BatchStudy& b, std::size_t i) {
  if (b.experiment) {
    const auto c = b.experiment->cell(i);
    return {i, c.session, c.config_hash};
  }
  return {i, study::cellFile("safety", i, ".txt"),
          recordings::fnv1a64Hex(b.canonical + ":" + std::to_string(i))};
}

// The index's metrics of a flown cell: every column analyze gives (the metrics, the airspace metrics, the
// haptic cue statistics: docs/metrics.md), recomputed from the session as written; a cell that failed has
// only the summary's metrics.
std::vector<study::MetricRow> indexMetrics(const std::string& dir, const std::string& session,
                                           const recordings::Summary& summary, int rc) {
  std::vector<study::MetricRow> metrics;
  std::error_code ec;
  const fs::path path = fs::path(dir) / session;
  if (rc == 0 && fs::is_regular_file(path, ec)) {
    const auto r = study::analyzeSessionFile(path.string());
    for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k)
      metrics.push_back({recordings::analysisColumnName(k), recordings::analysisColumnUnit(k),
                         recordings::analysisColumnValue(k, r.a)});
    return metrics;
  }
  for (const auto& def : recordings::metricDefs())
    metrics.push_back({def.name, def.unit, def.get(summary.metrics)});
  return metrics;
}

int runExperimentCell(const BatchStudy& b, const std::string& dir, std::size_t i, bool print_command) {
  const auto& st = *b.experiment;
  const auto c = st.cell(i);
  const auto args = study::flyCommandLine(st, c);
  if (print_command) {
    std::printf("cd %s &&", dir.c_str());
    std::printf(" pavtrainer");
    for (const auto& a : args) std::printf(" '%s'", a.c_str());
    std::printf("\n");
    return 0;
  }
  fs::create_directories(fs::path(dir) / "sessions");
  fs::create_directories(fs::path(dir) / "pilots");
  if (existingResult(dir, c.session, c.config_hash, false) == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists for this configuration (%s)\n", i, b.cells,
                c.session.c_str(), c.config_hash.c_str());
    return 0;
  }
  // A cell that was preempted or killed left its journal: the cell is deterministic, so it flies again.
  const fs::path journal = fs::path(dir) / (c.session + ".journal");
  std::error_code ec;
  if (fs::exists(journal, ec)) {
    std::fprintf(stderr, "pavtrainer: %s: an interrupted run's journal; the cell is flown again\n",
                 journal.string().c_str());
    fs::remove(journal, ec);
  }
  const fs::path pilot = fs::path(dir) / c.pilot_file;
  if (!fs::exists(pilot, ec) || readText(pilot.string()) != c.pilot_script)
    recordings::writeFileAtomically(pilot.string(), c.pilot_script);
  study::StudyIndex index((fs::path(dir) / "study.sqlite").string(), indexMeta(b));
  study::CellRow row;
  row.cell = static_cast<std::int64_t>(i);
  row.config_hash = c.config_hash;
  row.participant = c.participant_id;
  row.condition = c.condition_name;
  row.position = static_cast<std::int64_t>(c.position);
  row.scenario = c.scenario_name;
  row.lesson = c.lesson;
  row.seed = c.seed;
  row.session = c.session;
  row.started_utc = wallUtc();
  row.host = hostName();
  row.pid = getpid();
  index.started(row);
  const auto t0 = std::chrono::steady_clock::now();
  recordings::Summary summary;
  int rc = 1;
  const fs::path here = fs::current_path();
  try {
    fs::current_path(dir);  // the cell's paths are relative to the results folder (the same bytes anywhere)
    rc = runFlyCommandLine(args, &summary);
    fs::current_path(here);
  } catch (const std::exception& e) {
    fs::current_path(here, ec);
    row.status = "failed";
    row.error = e.what();
    row.finished_utc = wallUtc();
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    index.finished(row, {}, std::nullopt);
    throw;
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.finished_utc = wallUtc();
  row.status = rc == 0 ? "done" : "failed";
  row.outcome = summary.status;
  auto metrics = indexMetrics(dir, c.session, summary, rc);
  std::string lesson_text;
  if (!c.lesson.empty() && summary.lesson) {
    // The lesson's verdict and points, in the row and as two more metrics (docs/studies.md#lessons).
    const auto& r = *summary.lesson;
    row.lesson_passed = r.passed;
    row.lesson_score = r.score;
    row.lesson_max_score = r.max_score;
    metrics.push_back({"lesson_passed", "1", r.passed ? 1.0 : 0.0});
    metrics.push_back({"lesson_score", "points", r.score});
    char b2[256];
    std::snprintf(b2, sizeof b2, " (lesson %s, %s, %.1f of %.0f points)", c.lesson.c_str(),
                  r.passed ? "passed" : "failed", r.score, r.max_score);
    lesson_text = b2;
  }
  index.finished(row, metrics, std::nullopt);
  std::printf("cell %zu of %zu: %s, %s, %s, seed %llu: %s%s in %.2f s -> %s\n", i, b.cells,
              c.participant_id.c_str(), c.condition_name.c_str(),
              (c.lesson.empty() ? c.scenario_name : c.lesson).c_str(),
              static_cast<unsigned long long>(c.seed), row.status.c_str(), lesson_text.c_str(), row.wall_s,
              (fs::path(dir) / c.session).string().c_str());
  return rc;
}

int runSafetyCell(const BatchStudy& b, const std::string& dir, std::size_t i) {
  const auto& s = *b.safety;
  const auto plan = planCell(b, i);
  fs::create_directories(fs::path(dir) / "safety");
  if (existingResult(dir, plan.rel, plan.config_hash, true) == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists\n", i, b.cells, plan.rel.c_str());
    return 0;
  }
  const std::size_t encounter = i / b.conds.size(), k = i % b.conds.size();
  study::StudyIndex index((fs::path(dir) / "study.sqlite").string(), indexMeta(b));
  study::CellRow row;
  row.cell = static_cast<std::int64_t>(i);
  row.config_hash = plan.config_hash;
  row.condition = b.conds[k].name;
  row.position = static_cast<std::int64_t>(k);
  row.scenario = "encounter " + std::to_string(encounter);
  row.seed = s.seed;
  row.session = plan.rel;
  row.started_utc = wallUtc();
  row.host = hostName();
  row.pid = getpid();
  index.started(row);
  const auto t0 = std::chrono::steady_clock::now();
  auto results = safety::runRange(s.seed, encounter, 1, b.careless, {b.conds[k]}, s.overrides);
  if (results.size() != 1) throw std::runtime_error("safety cell " + std::to_string(i) + ": no result");
  auto r = results.front();
  r.condition = k;
  const std::string line = safety::resultLine(r);
  recordings::writeFileAtomically((fs::path(dir) / plan.rel).string(), plan.config_hash + "\n" + line + "\n");
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.finished_utc = wallUtc();
  row.status = "done";
  row.outcome = r.collisions > 0 ? "collided" : "clear";
  study::SafetyRow q;
  q.cell = row.cell;
  q.encounter = static_cast<std::int64_t>(encounter);
  q.family = safety::familyName(static_cast<safety::Family>(r.family));
  q.condition = b.conds[k].name;
  q.collisions = r.collisions;
  q.ground_contacts = r.ground_contacts;
  q.min_clearance_m = r.min_clearance_m;
  q.standoff_m = r.standoff_m;
  q.reversals = r.reversals;
  q.reversals_any = r.reversals_any;
  q.bounces = r.bounces;
  q.reached = r.reached;
  q.reach_s = r.reach_s;
  q.nominal_s = r.nominal_s;
  q.speed_mps = r.speed_mps;
  q.line = line;
  index.finished(row, {}, q);
  std::printf("cell %zu of %zu: encounter %zu (%s), %s: %s in %.2f s\n", i, b.cells, encounter,
              q.family.c_str(), q.condition.c_str(), row.outcome.c_str(), row.wall_s);
  return 0;
}

// Every cell not yet done (of `only` when given), `jobs` processes at a time, in index order.
int runAll(const BatchOptions& o, const BatchStudy& b, const std::vector<std::size_t>* only = nullptr) {
  std::vector<std::size_t> todo;
  std::size_t skipped = 0;
  std::vector<std::size_t> all;
  if (!only)
    for (std::size_t i = 0; i < b.cells; ++i) all.push_back(i);
  for (const std::size_t i : only ? *only : all) {
    const auto plan = planCell(b, i);
    if (existingResult(o.out, plan.rel, plan.config_hash, b.kind == "safety") == Existing::kSame)
      ++skipped;
    else
      todo.push_back(i);
  }
  std::printf("study        %s (%s): %zu cells%s, %zu done before, %zu to run in %zu processes\n",
              b.name.c_str(), b.hash.c_str(), only ? only->size() : b.cells, only ? " (pilot run)" : "",
              skipped, todo.size(), std::min(*o.jobs, std::max<std::size_t>(todo.size(), 1)));
  std::fflush(stdout);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, failed = 0, done = 0;
  // The index made (or opened) once before the cells start, and closed again: no SQLite handle crosses a
  // fork.
  if (!todo.empty()) study::StudyIndex((fs::path(o.out) / "study.sqlite").string(), indexMeta(b));
  std::fflush(stdout);
  std::fflush(stderr);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < *o.jobs) {
      // A forked copy of this process (single-threaded here: nothing has started a thread) runs the cell as
      // `batch --index I` would, without loading the program again (about 0.1 s a cell on this machine).
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if (pid == 0) {
        const int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0) dup2(devnull, STDOUT_FILENO);
        int rc = 1;
        try {
          rc = b.experiment ? runExperimentCell(b, o.out, todo[next], false)
                            : runSafetyCell(b, o.out, todo[next]);
        } catch (const ConfigError& e) {
          std::fprintf(stderr, "pavtrainer: %s\n", e.what());
          rc = 2;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "pavtrainer: error: %s\n", e.what());
          rc = 1;
        }
        std::fflush(stdout);
        std::fflush(stderr);
        _exit(rc);
      }
      running[pid] = todo[next++];
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    ok ? ++done : ++failed;
    if (!ok)
      std::printf("cell %zu: FAILED (exit %d; its message is above)\n", it->second,
                  WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    running.erase(it);
  }
  std::printf("done         %zu run, %zu skipped, %zu failed -> %s (pavtrainer analyze %s)\n", done, skipped,
              failed, o.out.c_str(), o.out.c_str());
  return failed > 0 ? 1 : 0;
}

// --pilot-run N: the cells of the first N participants in every condition, on the first task and seed (real
// cells of the study: a later full run skips them), then the metrics that cannot differ between the
// conditions (recordings::sensitivityCheck) named as warnings before the study is run.
int pilotRun(const BatchOptions& o, const BatchStudy& b) {
  if (!b.experiment)
    throw ConfigError("(command line)", "--pilot-run", "", "is for an experiment file, not --suite safety");
  const std::size_t n = *o.pilot_run;
  if (n < 1)
    throw ConfigError("(command line)", "--pilot-run", std::to_string(n), "must be >= 1 participants");
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < b.cells; ++i) {
    const auto c = b.experiment->cell(i);
    if (c.participant < n && c.scenario == 0 && c.seed_index == 0) cells.push_back(i);
  }
  BatchOptions run = o;
  if (!run.jobs) run.jobs = 1;
  const int rc = runAll(run, b, &cells);
  std::vector<recordings::AnalyzedSession> sessions;
  for (const std::size_t i : cells) {
    const fs::path path = fs::path(o.out) / b.experiment->cell(i).session;
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) sessions.push_back(study::analyzeSessionFile(path.string()).a);
  }
  const auto warnings = recordings::sensitivityCheck(sessions);
  std::printf("pilot run    %zu sessions (%zu participants x %zu conditions, task %s, seed %llu)\n",
              sessions.size(), std::min(n, b.experiment->experiment.participants.size()),
              b.experiment->experiment.conditions.size(), b.experiment->cell(0).scenario_name.c_str(),
              static_cast<unsigned long long>(b.experiment->cell(0).seed));
  if (warnings.empty())
    std::printf("sensitivity  every metric defined here varies between conditions or participants\n");
  std::fputs(recordings::sensitivityText(warnings).c_str(), stderr);
  return rc;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A value of an #SBATCH line: sbatch reads those lines itself (no shell), so a value is refused unless it is
// made of the characters Slurm's own time, memory, partition and account syntaxes use.
std::string slurmValue(const char* option, const std::string& v) {
  if (v.empty() || v.size() > 128 ||
      v.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.:,+-@") !=
          std::string::npos)
    throw ConfigError("(command line)", option, v.substr(0, 60),
                      "must be a Slurm value of letters, digits and _ . : , + - @ (e.g. --time 0:30:00, "
                      "--mem 2G)");
  return v;
}

// The #SBATCH lines and the task's loop over its cells: task t runs cells t*K .. t*K+K-1 (K cells per task),
// each as `batch --index I` (a cell already done is skipped, so a resubmitted array resumes).
std::string slurmScript(const SlurmOptions& so, const BatchStudy& b, const std::string& file,
                        const std::string& cmd, const std::string& logs, const std::string& exe,
                        const std::string& data, std::size_t per_task, std::size_t tasks) {
  std::string t = "#!/bin/bash\n# pavtrainer batch: " + b.name + " (" + b.hash + "), " +
                  std::to_string(b.cells) + " cells, " + std::to_string(per_task) + " per array task, " +
                  std::to_string(tasks) + " tasks (docs/studies.md). Submit: sbatch " + shellQuote(file) +
                  "\n";
  t += "#SBATCH --job-name=pav-" + slurmValue("name", b.name) + "\n";
  t += "#SBATCH --array=0-" + std::to_string(tasks - 1) +
       (so.throttle ? "%" + std::to_string(*so.throttle) : std::string()) + "\n";
  t += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!so.time.empty()) t += "#SBATCH --time=" + slurmValue("--time", so.time) + "\n";
  if (!so.mem.empty()) t += "#SBATCH --mem=" + slurmValue("--mem", so.mem) + "\n";
  if (!so.partition.empty()) t += "#SBATCH --partition=" + slurmValue("--partition", so.partition) + "\n";
  if (!so.account.empty()) t += "#SBATCH --account=" + slurmValue("--account", so.account) + "\n";
  // %A (the array's job id) keeps a resubmission's logs beside the first one's instead of over them.
  t += "#SBATCH --output=" + logs + "/task-%A_%a.out\n#SBATCH --error=" + logs + "/task-%A_%a.err\n";
  t += "# The data folder (scenarios, pilots, schemas) and the binary by absolute paths: both must be on a "
       "file "
       "system the compute nodes see.\n";
  t += "export PAVTRAINER_DATA=" + shellQuote(data) + "\n";
  t += "PAVTRAINER=" + shellQuote(exe) + "\n";
  t += "first=$(( SLURM_ARRAY_TASK_ID * " + std::to_string(per_task) + " ))\n";
  t += "last=$(( first + " + std::to_string(per_task - 1) + " ))\n";
  t += "if (( last > " + std::to_string(b.cells - 1) + " )); then last=" + std::to_string(b.cells - 1) +
       "; fi\n";
  t += "rc=0\nfor (( i = first; i <= last; i++ )); do\n  \"$PAVTRAINER\" " + cmd +
       " --index \"$i\" || rc=$?\ndone\nexit $rc\n";
  return t;
}

int writeSlurm(const BatchOptions& o, const BatchStudy& b) {
  const std::string file = o.slurm.empty() ? (fs::path(o.out) / "batch.sbatch").string() : o.slurm;
  checkFiles({}, {{"--slurm", file, recordings::OutputKind::kDerived}});
  const auto& so = o.slurm_opts;
  if (so.cells_per_task < 1)
    throw ConfigError("(command line)", "--cells-per-task", std::to_string(so.cells_per_task),
                      "must be >= 1");
  if (so.max_array_size < 1)
    throw ConfigError("(command line)", "--max-array-size", std::to_string(so.max_array_size),
                      "must be >= 1");
  if (so.throttle && *so.throttle < 1)
    throw ConfigError("(command line)", "--array-throttle", std::to_string(*so.throttle), "must be >= 1");
  // Array indices run 0..MaxArraySize-1: more cells per task when the study would need more tasks.
  std::size_t per_task = so.cells_per_task;
  if ((b.cells + per_task - 1) / per_task > so.max_array_size) {
    per_task = (b.cells + so.max_array_size - 1) / so.max_array_size;
    std::printf(
        "cells/task   %zu (raised from %zu: %zu cells in at most %zu array tasks, --max-array-size)\n",
        per_task, so.cells_per_task, b.cells, so.max_array_size);
  }
  const std::size_t tasks = (b.cells + per_task - 1) / per_task;
  const std::string exe = fs::canonical("/proc/self/exe").string();
  const std::string data = so.data.empty() ? fs::absolute(trainer::dataDir().path).lexically_normal().string()
                                           : fs::absolute(so.data).lexically_normal().string();
  if (so.data.empty() && trainer::dataDir().origin == "source tree")
    std::fprintf(
        stderr,
        "pavtrainer: warning: --slurm: the data is this build's source tree (%s): install the trainer "
        "(cmake --install) where the nodes see it, or give --data DIR\n",
        data.c_str());
  std::string cmd = "batch";
  if (o.suite.empty()) cmd += " " + shellQuote(b.source);
  cmd += " --out " + shellQuote(fs::absolute(o.out).string());
  if (!o.suite.empty()) {
    cmd += " --suite safety --count " + std::to_string(o.count) + " --seed " + shellQuote(o.seed) +
           " --mode " + shellQuote(o.mode);
    if (o.ablation) cmd += " --ablation";
    for (const auto& s : o.sets) cmd += " --set " + shellQuote(s);
  }
  const std::string logs = fs::absolute(fs::path(o.out) / "logs").string();
  if (logs.find_first_of(" \t\n\"'\\%") != std::string::npos)
    throw ConfigError(
        "(command line)", "--out", o.out,
        "holds a space, quote, backslash or %: an #SBATCH --output path cannot (use another --out)");
  fs::create_directories(logs);
  recordings::writeFileAtomically(file, slurmScript(so, b, file, cmd, logs, exe, data, per_task, tasks));
  chmod(file.c_str(), 0755);
  std::printf("sbatch       %s (%zu array tasks of %zu cells): sbatch %s\n", file.c_str(), tasks, per_task,
              file.c_str());
  return 0;
}

int batch(const BatchOptions& o) {
  const BatchStudy b = loadBatchStudy(o);
  if (o.print_count) {
    std::printf("%zu\n", b.cells);
    return 0;
  }
  if (o.out.empty())
    throw ConfigError("(command line)", "--out", "(missing)", "is required: the results folder");
  if (o.slurm_given && (o.jobs || !o.index.empty()))
    throw ConfigError("(command line)", "--slurm", o.slurm,
                      "writes the array script only: not with --jobs or --index");
  if (o.jobs && (*o.jobs < 1 || *o.jobs > 256))
    throw ConfigError("(command line)", "--jobs", std::to_string(*o.jobs), "must be in [1, 256]");
  if (!o.index.empty() && o.jobs)
    throw ConfigError("(command line)", "--jobs", std::to_string(*o.jobs),
                      "is not taken with --index (one cell)");
  std::string index = o.index;
  const char* source = "--index";
  if (index.empty() && !o.jobs && !o.slurm_given && !o.pilot_run) {
    if (const char* v = std::getenv("SLURM_ARRAY_TASK_ID"); v && *v) {
      index = v;
      source = "SLURM_ARRAY_TASK_ID";
    } else if (const char* w = std::getenv("JOB_COMPLETION_INDEX"); w && *w) {
      index = w;
      source = "JOB_COMPLETION_INDEX";
    } else {
      throw ConfigError(
          "(command line)", "--index", "(missing)",
          "give --index I (or SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX), --jobs N, --slurm or "
          "--print-count");
    }
  }
  std::optional<std::size_t> cell;
  if (!index.empty()) {
    const auto i = parseIndex(source, index);
    if (i >= b.cells)
      throw ConfigError("(command line)", source, index,
                        "is out of range: the study has " + std::to_string(b.cells) + " cells, 0.." +
                            std::to_string(b.cells - 1));
    cell = i;
  }
  if (o.print_command) {
    if (!cell || !b.experiment)
      throw ConfigError("(command line)", "--print-command", "", "needs --index and an experiment file");
    return runExperimentCell(b, o.out, *cell, true);
  }
  prepareFolder(b, o.out);
  if (o.slurm_given) return writeSlurm(o, b);
  if (o.pilot_run) {
    if (cell) throw ConfigError("(command line)", "--pilot-run", "", "is not taken with --index");
    return pilotRun(o, b);
  }
  if (cell) return b.experiment ? runExperimentCell(b, o.out, *cell, false) : runSafetyCell(b, o.out, *cell);
  return runAll(o, b);
}

}  // namespace

Command addBatchCommand(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  auto* c =
      app.add_subcommand("batch", "a study's cells: one (--index), all here (--jobs), or an sbatch array");
  c->add_option("experiment", o->experiment,
                "experiment file (docs/studies.md), or a built-in name (assets/studies)");
  c->add_option("--out", o->out, "the results folder (made if absent; another experiment's is refused)");
  c->add_option("--index", o->index,
                "run exactly this cell (default: SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX)");
  c->add_option("--jobs", o->jobs, "run every cell here, N processes at a time");
  c->add_flag("--print-count", o->print_count, "print the number of cells and exit");
  c->add_flag("--print-command", o->print_command,
              "with --index: print the cell's fly command line and exit");
  c->add_option("--slurm", o->slurm, "write an sbatch array script (default DIR/batch.sbatch)")
      ->expected(0, 1)
      ->each([o](const std::string&) { o->slurm_given = true; });
  c->add_option("--time", o->slurm_opts.time, "--slurm: #SBATCH --time (e.g. 0:30:00)");
  c->add_option("--mem", o->slurm_opts.mem, "--slurm: #SBATCH --mem (e.g. 2G)");
  c->add_option("--partition", o->slurm_opts.partition, "--slurm: #SBATCH --partition");
  c->add_option("--account", o->slurm_opts.account, "--slurm: #SBATCH --account");
  c->add_option("--cells-per-task", o->slurm_opts.cells_per_task,
                "--slurm: cells run by each array task (1)");
  c->add_option("--max-array-size", o->slurm_opts.max_array_size,
                "--slurm: the cluster's MaxArraySize (1001): more cells per task when needed to fit");
  c->add_option("--array-throttle", o->slurm_opts.throttle, "--slurm: at most N array tasks at once (%N)");
  c->add_option("--data", o->slurm_opts.data,
                "--slurm: the data folder the tasks read (PAVTRAINER_DATA; default: this binary's)");
  c->add_option("--suite", o->suite, "safety: the safety suite's encounters x conditions as cells");
  c->add_option("--count", o->count, "--suite safety: encounters (default 1000)");
  c->add_option("--seed", o->seed, "--suite safety: the suite's seed (default 1)");
  c->add_option("--mode", o->mode, "--suite safety: paper | improved | both (default)");
  c->add_flag("--ablation", o->ablation, "--suite safety: also each improved change alone");
  c->add_option("--set", o->sets, "--suite safety: a scenario override for every encounter");
  auto pilot = std::make_shared<std::string>();
  c->add_option(
       "--pilot-run", *pilot,
       "run the cells of the first N participants (default 2; every condition, first task and seed), "
       "then warn about metrics that do not vary")
      ->expected(0, 1);
  return {c, [o, c, pilot] {
            BatchOptions opts = *o;
            opts.slurm_given = opts.slurm_given || c->count("--slurm") > 0;
            if (c->count("--pilot-run") > 0)
              opts.pilot_run = pilot->empty() ? std::size_t{2} : parseIndex("--pilot-run", *pilot);
            return batch(opts);
          }};
}

}  // namespace pav::cli

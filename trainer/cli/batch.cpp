// pavtrainer batch: a study's cells (docs/studies.md). --index I runs exactly one cell (the contract of Slurm
// job arrays, Kubernetes indexed Jobs and GNU parallel; SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX stand in
// for
// --index); --jobs N runs every cell here, N processes at a time (forked copies, each running one cell as
// --index);
// --print-count, --slurm. A cell is `pavtrainer fly` (runFlyCommandLine: the same parser and function) run in
// the results folder; its session's header carries the cell's configuration hash, so a cell already flown is
// skipped and a study resumes after a crash or a preemption.
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/pilot_script.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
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
  recordings::StudyFileContent c;
  c.kind = b.kind;
  c.name = b.name;
  c.experiment_hash = b.hash;
  c.experiment_path = b.source;
  c.created_utc = wallUtc();
  c.experiment_canonical = b.canonical;
  c.cells = b.cells;
  return recordings::studyFileJson(c);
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
  const std::string text = studyJson(b);  // before anything is made: a path JSON cannot hold is refused
  bool foreign = false;
  if (fs::is_directory(d, ec))
    for (const auto& e : fs::directory_iterator(d, ec))
      foreign = foreign || !ours(e.path().filename().string());
  if (foreign) {
    throw ConfigError("(command line)", "--out", dir,
                      "is a folder with files but no study.json: not a results folder; nothing was written");
  }
  // Created once, by whichever cell comes first: link() of a complete temporary file fails if another did.
  const std::string tmp = (d / (".study.json." + std::to_string(getpid()))).string();
  try {
    fs::create_directories(d);
    recordings::writeFileAtomically(tmp, text);
  } catch (const std::exception& e) {  // a read-only or full file system: bad input, as fly --record says
    throw ConfigError("(command line)", "--out", dir,
                      std::string("cannot be made a results folder: ") + e.what() + "; nothing was run");
  }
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

// Reads a whole session for its checks (readSession's: every frame, the summary), keeping nothing.
struct SessionCheck final : recordings::SessionVisitor {
  void header(const recordings::Session&) override {}
  void frame(const recordings::Frame&) override {}
  void event(const recordings::Event&) override {}
};

enum class Existing { kNone, kSame, kDamaged };

// Whether the cell's result exists for this configuration; another configuration's is refused (exit 2). A
// result of this configuration that does not read as a complete one (a torn copy, a disk error) is kDamaged,
// why in *damage: the cell is flown again, never taken as done.
Existing existingResult(const std::string& dir, const std::string& rel, const std::string& config_hash,
                        bool safety, std::string* damage = nullptr) {
  const std::string path = (fs::path(dir) / rel).string();
  std::error_code ec;
  if (!fs::exists(path, ec) && !fs::is_symlink(path, ec)) return Existing::kNone;
  std::string seen;
  const auto damaged = [&](const std::string& why) {
    if (damage) *damage = why;
    return Existing::kDamaged;
  };
  if (safety) {
    const std::string text = readText(path);
    seen = text.substr(0, text.find('\n'));
    if (seen == config_hash) {
      // The hash line, one result line, a newline: what writeFileAtomically wrote.
      const auto second = text.find('\n', seen.size() + 1);
      if (second == std::string::npos || second + 1 != text.size() || second == seen.size() + 1)
        return damaged("not a complete result (a hash line and a result line)");
      return Existing::kSame;
    }
  } else {
    HeaderReader r;
    try {
      recordings::readSession(path, r);
    } catch (const HeaderSeen&) {
    } catch (const ConfigError& e) {
      return damaged(e.what());
    }
    seen = r.session.study ? r.session.study->config_hash : std::string("(none)");
    if (seen == config_hash) {
      SessionCheck check;
      try {
        recordings::readSession(path, check);
      } catch (const ConfigError& e) {
        return damaged(e.what());
      }
      return Existing::kSame;
    }
  }
  throw ConfigError(
      path, safety ? "line 1 (config hash)" : "header.study.config_hash", seen,
      "was made with another configuration of this cell (" + config_hash +
          " now: a scenario or pilot file changed?); nothing was overwritten (move it away to re-run)");
}

// A damaged result is kept for whoever wants to look at it (REL.damaged, .damaged.1, ...): the cell is
// deterministic and flies again into REL.
void setDamagedAside(const std::string& dir, const std::string& rel, const std::string& why) {
  const fs::path from = fs::path(dir) / rel;
  fs::path to = from.string() + ".damaged";
  std::error_code ec;
  for (int k = 1; fs::exists(to, ec) || fs::is_symlink(to, ec); ++k)
    to = from.string() + ".damaged." + std::to_string(k);
  fs::rename(from, to);
  std::fprintf(stderr, "pavtrainer: %s: %s; kept as %s, the cell is flown again\n", from.string().c_str(),
               why.c_str(), to.filename().string().c_str());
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

// A cell's row, as the cell describes it (what started() records).
study::CellRow cellRow(const study::Cell& c) {
  study::CellRow row;
  row.cell = static_cast<std::int64_t>(c.index);
  row.config_hash = c.config_hash;
  row.participant = c.participant_id;
  row.condition = c.condition_name;
  row.position = static_cast<std::int64_t>(c.position);
  row.scenario = c.scenario_name;
  row.lesson = c.lesson;
  row.seed = c.seed;
  row.session = c.session;
  return row;
}

// The index's metrics of a cell's session (indexMetrics); a lesson cell's verdict and points also in the row
// and as two more metrics (docs/studies.md#lessons).
std::vector<study::MetricRow> cellMetrics(const std::string& dir, const study::Cell& c,
                                          const recordings::Summary& summary, int rc, study::CellRow& row) {
  auto metrics = indexMetrics(dir, c.session, summary, rc);
  if (!c.lesson.empty() && summary.lesson) {
    const auto& r = *summary.lesson;
    row.lesson_passed = r.passed;
    row.lesson_score = r.score;
    row.lesson_max_score = r.max_score;
    metrics.push_back({"lesson_passed", "1", r.passed ? 1.0 : 0.0});
    metrics.push_back({"lesson_score", "points", r.score});
  }
  return metrics;
}

// The study index of DIR; one that cannot be opened (not a database, damaged, another layout, a read-only
// folder) is exit 2 with what to do, before the cell writes anything.
std::unique_ptr<study::StudyIndex> openIndex(const BatchStudy& b, const std::string& dir,
                                             bool verify = false) {
  const std::string path = (fs::path(dir) / "study.sqlite").string();
  try {
    return std::make_unique<study::StudyIndex>(path, indexMeta(b), verify);
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "(the study index)", "(unusable)",
                      std::string(e.what()) +
                          ": nothing was run. The sessions in sessions/ are the results (pavtrainer analyze "
                          "DIR reads them); move the index away (mv study.sqlite study.sqlite.bad) and run "
                          "again to start a new one, or make the folder writable");
  }
}

// Rows for cells whose sessions exist but the index does not list (it was deleted, or moved away as
// damaged): the sessions are the results, so the index is rebuilt from them. Experiments only (a safety
// cell's row comes from its flight).
std::size_t reindexSessions(const BatchStudy& b, const std::string& dir,
                            const std::vector<std::size_t>& cells, study::StudyIndex& index) {
  if (!b.experiment || cells.empty()) return 0;
  std::set<std::int64_t> listed;
  for (const auto& r : index.cells())
    if (r.status == "done") listed.insert(r.cell);
  std::size_t added = 0;
  for (const auto i : cells) {
    if (listed.count(static_cast<std::int64_t>(i))) continue;
    const auto c = b.experiment->cell(i);
    const auto session = recordings::readSession((fs::path(dir) / c.session).string());
    auto row = cellRow(c);
    row.started_utc = row.finished_utc = session.created_utc;
    row.host = "(re-indexed from the session)";
    index.started(row);
    row.status = "done";
    row.outcome = session.summary.status;
    const auto metrics = cellMetrics(dir, c, session.summary, 0, row);
    index.finished(row, metrics, std::nullopt);
    ++added;
  }
  return added;
}

int runExperimentCell(const BatchStudy& b, const std::string& dir, std::size_t i, bool print_command) {
  const auto& st = *b.experiment;
  const auto c = st.cell(i);
  const auto args = study::flyCommandLine(st, c);
  if (print_command) {
    // Each word quoted for a POSIX shell: pasted or eval'ed, the line runs this command and nothing else.
    std::string line = "cd " + study::shellQuote(dir) + " && pavtrainer";
    for (const auto& a : args) {
      if (a.find('\0') != std::string::npos)
        throw ConfigError("(command line)", "--print-command", a.substr(0, a.find('\0')),
                          "an argument holds a NUL byte, which no shell can pass");
      line += " " + study::shellQuote(a);
    }
    std::printf("%s\n", line.c_str());
    return 0;
  }
  fs::create_directories(fs::path(dir) / "sessions");
  fs::create_directories(fs::path(dir) / "pilots");
  std::string damage;
  const auto existing = existingResult(dir, c.session, c.config_hash, false, &damage);
  if (existing == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists for this configuration (%s)\n", i, b.cells,
                c.session.c_str(), c.config_hash.c_str());
    if (reindexSessions(b, dir, {i}, *openIndex(b, dir)) > 0)
      std::printf("cell %zu of %zu: its row re-indexed from the session (the index did not list it)\n", i,
                  b.cells);
    return 0;
  }
  if (existing == Existing::kDamaged) setDamagedAside(dir, c.session, damage);
  // A cell that was preempted or killed left its journal: the cell is deterministic, so it flies again.
  const fs::path journal = fs::path(dir) / (c.session + ".journal");
  std::error_code ec;
  if (recordings::journalInUse(journal.string())) {
    // A requeued task while the first still runs, or two schedulers on one folder: the other flies it.
    std::printf("cell %zu of %zu: skipped, another process is flying it now (%s is in use)\n", i, b.cells,
                journal.string().c_str());
    return 0;
  }
  if (fs::exists(journal, ec)) {
    std::fprintf(stderr, "pavtrainer: %s: an interrupted run's journal; the cell is flown again\n",
                 journal.string().c_str());
    fs::remove(journal, ec);
  }
  auto index = openIndex(b, dir);  // before anything of the cell is written
  const fs::path pilot = fs::path(dir) / c.pilot_file;
  if (!fs::exists(pilot, ec) || readText(pilot.string()) != c.pilot_script)
    recordings::writeFileAtomically(pilot.string(), c.pilot_script);
  study::CellRow row = cellRow(c);
  row.started_utc = wallUtc();
  row.host = hostName();
  row.pid = getpid();
  index->started(row);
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
    // Started at the same moment as another process flying this cell, which made the journal first: the
    // cell is that process's (its row is its own to finish).
    if (recordings::journalInUse(journal.string())) {
      std::printf("cell %zu of %zu: skipped, another process is flying it now (%s is in use)\n", i, b.cells,
                  journal.string().c_str());
      return 0;
    }
    // ... or one that finished it in the meantime: its session is the cell's result.
    std::string why;
    if (existingResult(dir, c.session, c.config_hash, false, &why) == Existing::kSame) {
      std::printf("cell %zu of %zu: skipped, another process flew it meanwhile (%s)\n", i, b.cells,
                  c.session.c_str());
      return 0;
    }
    row.status = "failed";
    row.error = e.what();
    row.finished_utc = wallUtc();
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    index->finished(row, {}, std::nullopt);
    throw;
  }
  row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.finished_utc = wallUtc();
  row.status = rc == 0 ? "done" : "failed";
  row.outcome = summary.status;
  const auto metrics = cellMetrics(dir, c, summary, rc, row);
  std::string lesson_text;
  if (!c.lesson.empty() && summary.lesson) {
    const auto& r = *summary.lesson;
    char b2[256];
    std::snprintf(b2, sizeof b2, " (lesson %s, %s, %.1f of %.0f points)", c.lesson.c_str(),
                  r.passed ? "passed" : "failed", r.score, r.max_score);
    lesson_text = b2;
  }
  index->finished(row, metrics, std::nullopt);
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
  std::string damage;
  const auto existing = existingResult(dir, plan.rel, plan.config_hash, true, &damage);
  if (existing == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists\n", i, b.cells, plan.rel.c_str());
    return 0;
  }
  if (existing == Existing::kDamaged) setDamagedAside(dir, plan.rel, damage);
  const std::size_t encounter = i / b.conds.size(), k = i % b.conds.size();
  auto index = openIndex(b, dir);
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
  index->started(row);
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
  index->finished(row, {}, q);
  std::printf("cell %zu of %zu: encounter %zu (%s), %s: %s in %.2f s\n", i, b.cells, encounter,
              q.family.c_str(), q.condition.c_str(), row.outcome.c_str(), row.wall_s);
  return 0;
}

// The signals that stop a --jobs parent, caught for as long as it lives.
volatile std::sig_atomic_t g_stop_signal = 0;  // the only global: a signal handler's flag

class StopSignals {
 public:
  StopSignals() {
    struct sigaction on {};
    on.sa_handler = [](int sig) { g_stop_signal = sig; };
    sigemptyset(&on.sa_mask);
    for (std::size_t k = 0; k < kSignals.size(); ++k) sigaction(kSignals[k], &on, &old_[k]);
  }
  ~StopSignals() {
    for (std::size_t k = 0; k < kSignals.size(); ++k) sigaction(kSignals[k], &old_[k], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  int signal() const { return g_stop_signal; }
  // In a forked cell: the default actions again (the cell dies of the signal, its journal left).
  static void restoreDefaults() {
    for (const int sig : kSignals) std::signal(sig, SIG_DFL);
  }

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_{};
};

// What a stopped cell leaves: its journal and the temporary file of its session (REL.tmp.PID).
void removeLeftovers(const std::string& dir, const std::string& rel, pid_t pid) {
  std::error_code ec;
  const fs::path p = fs::path(dir) / rel;
  fs::remove(p.string() + ".journal", ec);
  fs::remove(p.string() + ".tmp." + std::to_string(pid), ec);
}

// DIR/study.sqlite (with its -wal and -shm) renamed to study.sqlite.damaged (.damaged.1, ...); the name.
std::string setIndexAside(const std::string& dir) {
  const fs::path db = fs::path(dir) / "study.sqlite";
  std::error_code ec;
  std::string suffix = ".damaged";
  for (int k = 1; fs::exists(db.string() + suffix, ec) || fs::is_symlink(db.string() + suffix, ec); ++k)
    suffix = ".damaged." + std::to_string(k);
  fs::rename(db, db.string() + suffix);
  for (const char* part : {"-wal", "-shm"})
    if (fs::exists(db.string() + part, ec)) fs::rename(db.string() + part, db.string() + suffix + part, ec);
  return db.filename().string() + suffix;
}

// Every cell not yet done (of `only` when given), `jobs` processes at a time, in index order.
int runAll(const BatchOptions& o, const BatchStudy& b, const std::vector<std::size_t>* only = nullptr) {
  std::vector<std::size_t> todo, done_before;
  std::vector<std::size_t> all;
  if (!only)
    for (std::size_t i = 0; i < b.cells; ++i) all.push_back(i);
  for (const std::size_t i : only ? *only : all) {
    const auto plan = planCell(b, i);
    if (existingResult(o.out, plan.rel, plan.config_hash, b.kind == "safety") == Existing::kSame)
      done_before.push_back(i);
    else
      todo.push_back(i);
  }
  const std::size_t skipped = done_before.size();
  std::printf("study        %s (%s): %zu cells%s, %zu done before, %zu to run in %zu processes\n",
              b.name.c_str(), b.hash.c_str(), only ? only->size() : b.cells, only ? " (pilot run)" : "",
              skipped, todo.size(), std::min(*o.jobs, std::max<std::size_t>(todo.size(), 1)));
  std::fflush(stdout);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, failed = 0, done = 0, stopped = 0;
  // The index made (or opened and checked: its integrity, its layout) once before the cells start, and
  // closed again: no SQLite handle crosses a fork. Cells done before that it does not list (a deleted index)
  // get their rows from their sessions.
  {
    std::unique_ptr<study::StudyIndex> index;
    try {
      index = openIndex(b, o.out, true);
    } catch (const ConfigError& e) {
      // --jobs runs the whole study here: an index that cannot be used is set aside, never deleted, and made
      // again from the sessions (a safety folder's rows come from its flights: refused as --index is).
      if (!b.experiment) throw;
      const std::string kept = setIndexAside(o.out);
      std::fprintf(stderr,
                   "pavtrainer: %s\npavtrainer: the study index is kept as %s; a new one is made from "
                   "the sessions\n",
                   e.what(), kept.c_str());
      index = openIndex(b, o.out, true);
    }
    if (const auto n = reindexSessions(b, o.out, done_before, *index))
      std::printf("index        %zu cells done before re-indexed from their sessions\n", n);
  }
  std::fflush(stdout);
  std::fflush(stderr);
  // SIGINT / SIGTERM / SIGHUP to this parent: no new cell starts, the running ones are stopped (SIGTERM:
  // they die as a preempted cell does) and reaped, their journals and temporary files removed (the cells
  // fly again on a resume); then the parent ends with the signal's status. A cell also dies with its parent
  // (PR_SET_PDEATHSIG): a parent killed by SIGKILL leaves no orphan flying on and racing the resume.
  StopSignals stop;
  const pid_t parent = getpid();
  while ((next < todo.size() && !stop.signal()) || !running.empty()) {
    if (stop.signal()) {
      for (const auto& [pid, cell] : running) kill(pid, SIGTERM);
    }
    while (!stop.signal() && next < todo.size() && running.size() < *o.jobs) {
      // A forked copy of this process (single-threaded here: nothing has started a thread) runs the cell as
      // `batch --index I` would, without loading the program again (about 0.1 s a cell on this machine).
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if (pid == 0) {
        StopSignals::restoreDefaults();
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(128 + SIGTERM);  // the parent died before prctl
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
    // Polled, so a signal between the check above and the wait is seen within 20 ms.
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0) {
      usleep(20000);
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    if (stop.signal() && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      removeLeftovers(o.out, planCell(b, it->second).rel, pid);
      ++stopped;
      running.erase(it);
      continue;
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    ok ? ++done : ++failed;
    if (!ok)
      std::printf("cell %zu: FAILED (exit %d; its message is above)\n", it->second,
                  WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
    running.erase(it);
  }
  if (const int sig = stop.signal()) {
    std::printf(
        "stopped      by signal %d: %zu run, %zu skipped, %zu failed, %zu stopped and %zu not started "
        "(they fly on a resume: the same command again)\n",
        sig, done, skipped, failed, stopped, todo.size() - next);
    std::fflush(stdout);
    return 128 + sig;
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
  if (rc >= 128) return rc;  // stopped by a signal: no verdict on a part of the pilot run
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

// The experiment file and the results folder's own study.json: what --slurm FILE must not replace.
std::vector<std::pair<std::string, std::string>> batchInputs(const BatchOptions& o, const BatchStudy& b) {
  std::vector<std::pair<std::string, std::string>> in;
  if (b.experiment) in.emplace_back("EXPERIMENT", b.source);
  std::error_code ec;
  const auto marker = fs::path(o.out) / "study.json";
  if (fs::exists(marker, ec)) in.emplace_back("--out", marker.string());
  return in;
}

// A path for the script's comment and #SBATCH lines; refused (exit 2, nothing written) when it cannot be
// written there safely.
std::string sbatchPath(const std::string& option, const std::string& value, const std::string& path) {
  const auto q = study::sbatchQuote(path);
  if (!q)
    throw ConfigError("(command line)", option, value,
                      "holds a control character (a newline, a tab, ...), a double quote or a backslash: it "
                      "cannot be written into an #SBATCH line safely; use another path");
  return *q;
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

// --slurm's resources and layout: a value sbatch would misread is refused (exit 2) before anything is made.
void checkSlurmOptions(const SlurmOptions& so) {
  if (so.cells_per_task < 1)
    throw ConfigError("(command line)", "--cells-per-task", std::to_string(so.cells_per_task),
                      "must be >= 1");
  if (so.max_array_size < 1)
    throw ConfigError("(command line)", "--max-array-size", std::to_string(so.max_array_size),
                      "must be >= 1");
  if (so.throttle && *so.throttle < 1)
    throw ConfigError("(command line)", "--array-throttle", std::to_string(*so.throttle), "must be >= 1");
  if (!so.time.empty()) slurmValue("--time", so.time);
  if (!so.mem.empty()) slurmValue("--mem", so.mem);
  if (!so.partition.empty()) slurmValue("--partition", so.partition);
  if (!so.account.empty()) slurmValue("--account", so.account);
}

std::string slurmFile(const BatchOptions& o) {
  return o.slurm.empty() ? (fs::path(o.out) / "batch.sbatch").string() : o.slurm;
}

// Before the results folder is made: a script that cannot be written safely, or would replace an input, is
// refused with nothing written.
void checkSlurm(const BatchOptions& o, const BatchStudy& b) {
  checkSlurmOptions(o.slurm_opts);
  const std::string file = slurmFile(o);
  sbatchPath("--out", o.out, fs::absolute(fs::path(o.out) / "logs").string());
  sbatchPath("--slurm", file, file);  // the comment line names it: no newline may end that line early
  std::error_code ec;
  const auto parent = fs::absolute(file).parent_path();
  // DIR/batch.sbatch: DIR is made by prepareFolder; the policy's checks on its folder wait until then.
  if (!o.slurm.empty() || fs::is_directory(parent, ec))
    checkFiles(batchInputs(o, b), {{"--slurm", file, recordings::OutputKind::kDerived}});
}

// The #SBATCH lines and the task's loop over its cells: task t runs cells t*K .. t*K+K-1 (K cells per task),
// each as `batch --index I` (a cell already done is skipped, so a resubmitted array resumes). logs_q is the
// logs folder as sbatchQuote writes it (in double quotes, % doubled); everything bash reads is shellQuote'd.
std::string slurmScript(const SlurmOptions& so, const BatchStudy& b, const std::string& file,
                        const std::string& cmd, const std::string& logs_q, const std::string& exe,
                        const std::string& data, std::size_t per_task, std::size_t tasks) {
  std::string t = "#!/bin/bash\n# pavtrainer batch: " + b.name + " (" + b.hash + "), " +
                  std::to_string(b.cells) + " cells, " + std::to_string(per_task) + " per array task, " +
                  std::to_string(tasks) + " tasks (docs/studies.md). Submit: sbatch " +
                  study::shellQuote(file) + "\n";
  t += "#SBATCH --job-name=pav-" + slurmValue("name", b.name) + "\n";
  t += "#SBATCH --array=0-" + std::to_string(tasks - 1) +
       (so.throttle ? "%" + std::to_string(*so.throttle) : std::string()) + "\n";
  t += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  if (!so.time.empty()) t += "#SBATCH --time=" + slurmValue("--time", so.time) + "\n";
  if (!so.mem.empty()) t += "#SBATCH --mem=" + slurmValue("--mem", so.mem) + "\n";
  if (!so.partition.empty()) t += "#SBATCH --partition=" + slurmValue("--partition", so.partition) + "\n";
  if (!so.account.empty()) t += "#SBATCH --account=" + slurmValue("--account", so.account) + "\n";
  // The log paths in double quotes with % doubled, the %A_%a pattern appended after them: %A (the array's
  // job id) keeps a resubmission's logs beside the first one's instead of over them.
  const auto pattern = [&](const char* suffix) {
    return logs_q.substr(0, logs_q.size() - 1) + "/task-%A_%a." + suffix + "\"";
  };
  t += "#SBATCH --output=" + pattern("out") + "\n#SBATCH --error=" + pattern("err") + "\n";
  t += "# The data folder (scenarios, pilots, schemas) and the binary by absolute paths: both must be on a "
       "file system the compute nodes see.\n";
  t += "export PAVTRAINER_DATA=" + study::shellQuote(data) + "\n";
  t += "PAVTRAINER=" + study::shellQuote(exe) + "\n";
  t += "first=$(( SLURM_ARRAY_TASK_ID * " + std::to_string(per_task) + " ))\n";
  t += "last=$(( first + " + std::to_string(per_task - 1) + " ))\n";
  t += "if (( last > " + std::to_string(b.cells - 1) + " )); then last=" + std::to_string(b.cells - 1) +
       "; fi\n";
  t += "rc=0\nfor (( i = first; i <= last; i++ )); do\n  \"$PAVTRAINER\" " + cmd +
       " --index \"$i\" || rc=$?\ndone\nexit $rc\n";
  return t;
}

int writeSlurm(const BatchOptions& o, const BatchStudy& b) {
  const auto& so = o.slurm_opts;
  checkSlurmOptions(so);
  const std::string file = slurmFile(o);
  const std::string logs = fs::absolute(fs::path(o.out) / "logs").string();
  const std::string logs_q = sbatchPath("--out", o.out, logs);
  checkFiles(batchInputs(o, b), {{"--slurm", file, recordings::OutputKind::kDerived}});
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
  if (o.suite.empty()) cmd += " " + study::shellQuote(b.source);
  cmd += " --out " + study::shellQuote(fs::absolute(o.out).string());
  if (!o.suite.empty()) {
    cmd += " --suite safety --count " + std::to_string(o.count) + " --seed " + study::shellQuote(o.seed) +
           " --mode " + study::shellQuote(o.mode);
    if (o.ablation) cmd += " --ablation";
    for (const auto& s : o.sets) cmd += " --set " + study::shellQuote(s);
  }
  fs::create_directories(logs);
  recordings::writeFileAtomically(file, slurmScript(so, b, file, cmd, logs_q, exe, data, per_task, tasks));
  chmod(file.c_str(), 0755);
  std::printf("sbatch       %s (%zu array tasks of %zu cells): sbatch %s\n", file.c_str(), tasks, per_task,
              study::shellQuote(file).c_str());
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
  if (o.slurm_given) checkSlurm(o, b);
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

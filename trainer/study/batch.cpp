#include "trainer/study/batch.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "recordings/analysis/analysis.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/output_policy.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/cells.hpp"
#include "trainer/study/pool.hpp"
#include "trainer/study/results_folder.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;

namespace {

BatchStudy loadSafetyStudy(const BatchRequest& o) {
  if (o.suite != "safety") throw ConfigError("(command line)", "--suite", o.suite, "must be safety");
  if (!o.experiment.empty())
    throw ConfigError("(command line)", "EXPERIMENT", o.experiment,
                      "is not taken with --suite (one or the other)");
  if (o.plain)
    throw ConfigError("(command line)", "--plain", "",
                      "is for an experiment's sessions (a safety cell's result is one line of text)");
  const auto& so = o.suite_options;
  BatchStudy b;
  b.suite = setUpSuite(so);
  SafetyStudy s;
  s.count = so.count;
  s.seed = b.suite.seed;
  s.mode = so.mode;
  s.ablation = so.ablation;
  s.overrides = so.sets;
  s.pilot = so.pilot;
  if (so.pilot != "careless") s.participants = so.participants;
  b.kind = "safety";
  b.name = "safety";
  b.canonical = s.canonical();
  b.hash = s.hash();
  b.source = "--suite safety";
  b.cells = s.count * b.suite.conds.size();
  b.safety = s;
  return b;
}

BatchStudy loadExperimentStudy(const BatchRequest& o) {
  if (o.experiment.empty())
    throw ConfigError("(command line)", "EXPERIMENT", "(missing)",
                      "is required: an experiment file, or --suite safety");
  const auto& so = o.suite_options;
  if (!so.sets.empty() || so.ablation)
    throw ConfigError("(command line)", so.ablation ? "--ablation" : "--set",
                      so.ablation ? "" : so.sets.front(),
                      "is for --suite safety (an experiment says its overrides in its conditions' \"set\")");
  if (so.pilot != "careless")
    throw ConfigError("(command line)", "--pilot", so.pilot,
                      "is for --suite safety (an experiment names its participants and their scripts)");
  const std::string path = trainer::resolveDataFile("EXPERIMENT", o.experiment, "studies");
  recordings::checkInputFile("EXPERIMENT", path);
  const std::string schema = (trainer::dataDir().path / "schema" / "experiment-v1.schema.json").string();
  BatchStudy b;
  b.experiment = loadStudy(fs::absolute(path).string(), schema);
  b.kind = "experiment";
  b.name = b.experiment->experiment.name;
  b.canonical = b.experiment->experiment.canonical;
  b.hash = b.experiment->experiment.hash;
  b.source = fs::absolute(path).lexically_normal().string();
  b.cells = b.experiment->cellCount();
  b.experiment->format = o.plain ? CellFormat::kPlain : CellFormat::kZstd;
  return b;
}

int runCell(const BatchStudy& b, const std::string& dir, std::size_t i, const FlyCell& fly) {
  return b.experiment ? runExperimentCell(b, dir, i, fly) : runSafetyCell(b, dir, i);
}

// The cells whose result exists for their configuration (done before), and the others, in index order.
struct CellSplit {
  std::vector<std::size_t> todo, done_before;
};
CellSplit splitCells(const BatchStudy& b, const std::string& dir, const std::vector<std::size_t>& cells) {
  CellSplit split;
  for (const std::size_t i : cells) {
    const auto plan = planCell(b, i);
    if (existingResult(dir, plan.rel, plan.config_hash, b.cellKind()) == Existing::kSame)
      split.done_before.push_back(i);
    else
      split.todo.push_back(i);
  }
  return split;
}

// The index made (or opened and checked: its integrity, its layout) once before the cells start, and closed
// again: no SQLite handle crosses a fork. Cells done before that it does not list (a deleted index) get their
// rows from their sessions.
void prepareIndex(const BatchStudy& b, const std::string& dir, const std::vector<std::size_t>& done_before) {
  std::unique_ptr<StudyIndex> index;
  try {
    index = openIndex(b, dir, true);
  } catch (const ConfigError& e) {
    // --jobs runs the whole study here: an index that cannot be used is set aside, never deleted, and made
    // again from the sessions (a safety folder's rows come from its flights: refused as --index is).
    if (!b.experiment) throw;
    const std::string kept = setIndexAside(dir);
    std::fprintf(stderr,
                 "pavtrainer: %s\npavtrainer: the study index is kept as %s; a new one is made from the "
                 "sessions\n",
                 e.what(), kept.c_str());
    index = openIndex(b, dir, true);
  }
  if (const auto n = reindexSessions(b, dir, done_before, *index))
    std::printf("index        %zu cells done before re-indexed from their sessions\n", n);
}

// Every cell of `cells` not yet done, `jobs` processes at a time, in index order (the process pool: each cell
// as `batch --index I` runs it, its output thrown away, its messages on standard error). SIGINT / SIGTERM /
// SIGHUP: the running cells are stopped and reaped, their journals and temporary files removed (they fly
// again on a resume); the exit status is then 128 + the signal.
int runCells(const std::string& dir, const BatchStudy& b, const FlyCell& fly, std::size_t jobs,
             const std::vector<std::size_t>& cells, bool pilot_run) {
  const auto split = splitCells(b, dir, cells);
  const auto& todo = split.todo;
  const std::size_t skipped = split.done_before.size();
  std::printf("study        %s (%s): %zu cells%s, %zu done before, %zu to run in %zu processes\n",
              b.name.c_str(), b.hash.c_str(), cells.size(), pilot_run ? " (pilot run)" : "", skipped,
              todo.size(), std::min(jobs, std::max<std::size_t>(todo.size(), 1)));
  std::fflush(stdout);
  prepareIndex(b, dir, split.done_before);
  std::size_t done = 0, failed = 0, stopped = 0;
  const auto pool = runPool(
      todo.size(), {jobs, false}, [&](std::size_t k) { return runCell(b, dir, todo[k], fly); },
      [&](const TaskEnd& end) {
        if (end.stopping && !end.ok()) {
          removeLeftovers(dir, planCell(b, todo[end.task]).rel, end.pid);
          ++stopped;
          return;
        }
        end.ok() ? ++done : ++failed;
        if (!end.ok())
          std::printf("cell %zu: FAILED (exit %d; its message is above)\n", todo[end.task], end.exitCode());
      });
  if (pool.signal) {
    std::printf(
        "stopped      by signal %d: %zu run, %zu skipped, %zu failed, %zu stopped and %zu not started "
        "(they fly on a resume: the same command again)\n",
        pool.signal, done, skipped, failed, stopped, todo.size() - pool.started);
    std::fflush(stdout);
    return 128 + pool.signal;
  }
  std::printf("done         %zu run, %zu skipped, %zu failed -> %s (pavtrainer analyze %s)\n", done, skipped,
              failed, dir.c_str(), dir.c_str());
  return failed > 0 ? 1 : 0;
}

// --pilot-run N: the cells of the first N participants in every condition, on the first task and seed (real
// cells of the study: a later full run skips them), then the metrics that cannot differ between the
// conditions (recordings::sensitivityCheck) named as warnings before the study is run.
int pilotRun(const BatchRequest& o, const BatchStudy& b, const FlyCell& fly) {
  if (!b.experiment)
    throw ConfigError("(command line)", "--pilot-run", "", "is for an experiment file, not --suite safety");
  const std::size_t n = *o.pilot_run;
  if (n < 1)
    throw ConfigError("(command line)", "--pilot-run", std::to_string(n), "must be >= 1 participants");
  const auto& st = *b.experiment;
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < b.cells; ++i) {
    const auto c = st.cell(i);
    if (c.participant < n && c.scenario == 0 && c.seed_index == 0) cells.push_back(i);
  }
  const int rc = runCells(o.out, b, fly, o.jobs.value_or(1), cells, true);
  if (rc >= 128) return rc;  // stopped by a signal: no verdict on a part of the pilot run
  std::vector<recordings::AnalyzedSession> sessions;
  for (const std::size_t i : cells) {
    const fs::path path = fs::path(o.out) / existingCellPath(o.out, StudyKind::kExperiment, i, st.format);
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) sessions.push_back(analyzeSessionFile(path.string()).a);
  }
  const auto warnings = recordings::sensitivityCheck(sessions);
  std::printf("pilot run    %zu sessions (%zu participants x %zu conditions, task %s, seed %llu)\n",
              sessions.size(), std::min(n, st.experiment.participants.size()),
              st.experiment.conditions.size(), st.cell(0).scenario_name.c_str(),
              static_cast<unsigned long long>(st.cell(0).seed));
  if (warnings.empty())
    std::printf("sensitivity  every metric defined here varies between conditions or participants\n");
  std::fputs(recordings::sensitivityText(warnings).c_str(), stderr);
  return rc;
}

// The batch command line an array task runs (before --index I), every word quoted for bash.
std::string batchCommand(const BatchRequest& o, const BatchStudy& b) {
  std::string cmd = "batch";
  if (o.suite.empty()) cmd += " " + shellQuote(b.source);
  cmd += " --out " + shellQuote(fs::absolute(o.out).string());
  if (o.suite.empty()) return o.plain ? cmd + " --plain" : cmd;
  const auto& so = o.suite_options;
  cmd += " --suite safety --count " + std::to_string(so.count) + " --seed " + shellQuote(so.seed) +
         " --mode " + shellQuote(so.mode);
  if (so.ablation) cmd += " --ablation";
  if (so.pilot != "careless")
    cmd += " --pilot " + shellQuote(so.pilot) + " --participants " + shellQuote(so.participants);
  for (const auto& s : so.sets) cmd += " --set " + shellQuote(s);
  return cmd;
}

SlurmJob slurmJob(const BatchRequest& o, const BatchStudy& b) {
  return {b.name,
          b.hash,
          b.cells,
          batchCommand(o, b),
          o.slurm.empty() ? (fs::path(o.out) / "batch.sbatch").string() : o.slurm,
          o.out};
}

// The experiment file and the results folder's own study.json: what --slurm FILE must not replace.
std::vector<std::pair<std::string, std::string>> batchInputs(const BatchRequest& o, const BatchStudy& b) {
  std::vector<std::pair<std::string, std::string>> in;
  if (b.experiment) in.emplace_back("EXPERIMENT", b.source);
  std::error_code ec;
  const auto marker = fs::path(o.out) / "study.json";
  if (fs::exists(marker, ec)) in.emplace_back("--out", marker.string());
  return in;
}

// --index I, or the scheduler's index (SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX) when nothing else
// says what to run; checked against the study's cells.
std::optional<std::size_t> cellToRun(const BatchRequest& o, const BatchStudy& b) {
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
  if (index.empty()) return std::nullopt;
  const auto i = parseUnsigned(source, index);
  if (i >= b.cells)
    throw ConfigError("(command line)", source, index,
                      "is out of range: the study has " + std::to_string(b.cells) + " cells, 0.." +
                          std::to_string(b.cells - 1));
  return i;
}

// The options that exclude each other, refused before anything is made.
void checkModes(const BatchRequest& o) {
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
}

}  // namespace

BatchStudy loadBatchStudy(const BatchRequest& o) {
  return o.suite.empty() ? loadExperimentStudy(o) : loadSafetyStudy(o);
}

int runBatch(const BatchRequest& o, const FlyCell& fly) {
  const BatchStudy b = loadBatchStudy(o);
  if (o.print_count) {
    std::printf("%zu\n", b.cells);
    return 0;
  }
  checkModes(o);
  const auto cell = cellToRun(o, b);
  if (o.print_command) {
    if (!cell || !b.experiment)
      throw ConfigError("(command line)", "--print-command", "", "needs --index and an experiment file");
    std::printf("%s\n", cellCommandLine(b, o.out, *cell).c_str());
    return 0;
  }
  if (o.slurm_given) checkSlurmJob(o.slurm_options, slurmJob(o, b), !o.slurm.empty(), batchInputs(o, b));
  prepareFolder(b, o.out);
  if (o.slurm_given) {
    writeSlurm(o.slurm_options, slurmJob(o, b), batchInputs(o, b));
    return 0;
  }
  if (o.pilot_run) {
    if (cell) throw ConfigError("(command line)", "--pilot-run", "", "is not taken with --index");
    return pilotRun(o, b, fly);
  }
  if (cell) return runCell(b, o.out, *cell, fly);
  std::vector<std::size_t> all(b.cells);
  for (std::size_t i = 0; i < b.cells; ++i) all[i] = i;
  return runCells(o.out, b, fly, *o.jobs, all, false);
}

}  // namespace pav::study

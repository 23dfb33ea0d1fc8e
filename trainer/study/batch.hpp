// pavtrainer batch (docs/studies.md): a study's cells. --index I runs exactly one cell (the contract of Slurm
// job arrays, Kubernetes indexed Jobs and GNU parallel; SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX stand in
// for --index); --jobs N runs every cell here, N at a time in the process pool (pool.hpp); --print-count,
// --slurm (slurm.hpp), --pilot-run. A cell is a `pavtrainer fly` command line run in the results folder; its
// session's header carries the cell's configuration hash, so a cell already flown is skipped and a study
// resumes after a crash or a preemption.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "recordings/session/session.hpp"
#include "trainer/study/safety_run.hpp"
#include "trainer/study/slurm.hpp"
#include "trainer/study/study.hpp"

namespace pav::study {

/// What `pavtrainer batch` was given.
struct BatchRequest {
  std::string experiment;  // an experiment file, or a built-in name (assets/studies); empty with suite
  std::string out;         // the results folder
  std::string index;       // --index I as given (empty: none)
  std::optional<std::size_t> jobs;
  bool print_count = false, print_command = false;
  bool plain = false;  // --plain: the cells' sessions as plain JSON (sessions/cell-NNNNNN.json), not zstd
  std::optional<std::size_t> pilot_run;  // N participants x every condition, the first task and seed
  std::string suite;                     // "safety": the safety suite's encounters x conditions as cells
  SuiteOptions suite_options;            // mode "both" unless given
  bool slurm_given = false;              // --slurm [FILE]
  std::string slurm;                     // FILE (default DIR/batch.sbatch)
  SlurmOptions slurm_options;
  BatchRequest() { suite_options.mode = "both"; }
};

/// Flies one cell: `pavtrainer fly ARGS...` (args[0] == "fly") with the results folder as the working
/// directory; its summary into *summary; returns fly's exit status. The command line passes its own fly
/// (runFlyCommandLine: the same parser and function), a test may pass another.
using FlyCell = std::function<int(const std::vector<std::string>& args, recordings::Summary* summary)>;

/// Runs the request (one cell, every cell, the pilot run, the count, the command line, the sbatch script) and
/// returns the exit status: 0, 1 when a cell failed, 128 + the signal that stopped --jobs. Bad input is a
/// recordings::ConfigError naming the option, thrown before anything is written.
int runBatch(const BatchRequest& request, const FlyCell& fly);

/// What the study is: an experiment file or the safety suite; its cells' count and identity.
struct BatchStudy {
  std::string kind, name, hash, canonical, source;  // kind "experiment" | "safety"
  std::optional<Study> experiment;
  std::optional<SafetyStudy> safety;
  Suite suite;  // kind "safety": the conditions and pilots resolved
  std::size_t cells = 0;
  StudyKind cellKind() const { return experiment ? StudyKind::kExperiment : StudyKind::kSafety; }
};
BatchStudy loadBatchStudy(const BatchRequest& request);

}  // namespace pav::study

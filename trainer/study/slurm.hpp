// batch --slurm (docs/studies.md, "On a cluster"): an sbatch array script whose task t runs cells t*K ..
// t*K+K-1, each as `batch ... --index I` (a cell already done is skipped, so a resubmitted array resumes).
// sbatch reads the #SBATCH lines itself (no shell): every value written there is checked against what sbatch
// would misread, every word bash reads is quoted for it; a value that cannot be written safely is refused
// (recordings::ConfigError, exit 2) before anything is made.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pav::study {

/// --slurm's resources and layout.
struct SlurmOptions {
  std::string time, mem, partition, account, data;  // data: PAVTRAINER_DATA of the tasks (default: ours)
  std::size_t cells_per_task = 1, max_array_size = 1001;
  std::optional<std::size_t> throttle;  // --array ...%N: at most N tasks at once
};

/// What the script runs.
struct SlurmJob {
  std::string name, hash;  // the study's: the job's name and the comment line
  std::size_t cells = 0;
  std::string command;  // the batch command line after the binary, without --index (each word shell-quoted)
  std::string file;     // the script's path
  std::string out;      // the results folder (the logs go to OUT/logs)
};

/// The options' values checked (a value sbatch would misread is refused).
void checkSlurmOptions(const SlurmOptions& options);

/// Before the results folder is made: a script that cannot be written safely, or would replace one of
/// inputs (option, path), is refused with nothing written. file_given: the script's path was given (not
/// OUT/batch.sbatch, whose folder the results folder's making checks).
void checkSlurmJob(const SlurmOptions& options, const SlurmJob& job, bool file_given,
                   const std::vector<std::pair<std::string, std::string>>& inputs);

/// Cells run by each array task: cells_per_task, raised when the study would need more than max_array_size
/// tasks.
std::size_t cellsPerTask(const SlurmOptions& options, std::size_t cells);

/// The script's text: the #SBATCH lines and the task's loop over its cells. exe and data: the binary and the
/// data folder as the nodes must see them (absolute).
std::string slurmScript(const SlurmOptions& options, const SlurmJob& job, const std::string& exe,
                        const std::string& data);

/// Writes the script (mode 0755) and OUT/logs, and says how to submit it. Checks as checkSlurmJob first.
void writeSlurm(const SlurmOptions& options, const SlurmJob& job,
                const std::vector<std::pair<std::string, std::string>>& inputs);

}  // namespace pav::study

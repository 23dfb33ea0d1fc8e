#include "trainer/study/slurm.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/output_policy.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/study/study.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;

namespace {

// A path for the script's comment and #SBATCH lines; refused (exit 2, nothing written) when it cannot be
// written there safely.
std::string sbatchPath(const std::string& option, const std::string& value, const std::string& path) {
  const auto q = sbatchQuote(path);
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

std::string logsFolder(const SlurmJob& job) {
  return fs::absolute(fs::path(job.out) / "logs").string();
}

// The script as an output of the run: it must not replace an input (the experiment, the folder's
// study.json), a device or a folder.
void checkScriptFile(const SlurmJob& job, const std::vector<std::pair<std::string, std::string>>& inputs) {
  std::vector<std::string> paths;
  for (const auto& [option, path] : inputs) {
    if (path.empty()) continue;
    recordings::checkInputFile(option, path);
    paths.push_back(path);
  }
  recordings::checkOutputs(paths, {{"--slurm", job.file, recordings::OutputKind::kDerived}}, false);
}

// The data folder the tasks read, and a warning when it is this build's source tree.
std::string taskData(const SlurmOptions& so) {
  if (!so.data.empty()) return fs::absolute(so.data).lexically_normal().string();
  const std::string data = fs::absolute(trainer::dataDir().path).lexically_normal().string();
  if (trainer::dataDir().origin == "source tree")
    std::fprintf(stderr,
                 "pavtrainer: warning: --slurm: the data is this build's source tree (%s): install the "
                 "trainer (cmake --install) where the nodes see it, or give --data DIR\n",
                 data.c_str());
  return data;
}

}  // namespace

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

void checkSlurmJob(const SlurmOptions& so, const SlurmJob& job, bool file_given,
                   const std::vector<std::pair<std::string, std::string>>& inputs) {
  checkSlurmOptions(so);
  sbatchPath("--out", job.out, logsFolder(job));
  sbatchPath("--slurm", job.file, job.file);  // the comment line names it: no newline may end that line early
  std::error_code ec;
  // OUT/batch.sbatch: OUT is made with the results folder; the policy's checks on its folder wait until then.
  if (file_given || fs::is_directory(fs::absolute(job.file).parent_path(), ec)) checkScriptFile(job, inputs);
}

std::size_t cellsPerTask(const SlurmOptions& so, std::size_t cells) {
  // Array indices run 0..MaxArraySize-1: more cells per task when the study would need more tasks.
  if ((cells + so.cells_per_task - 1) / so.cells_per_task <= so.max_array_size) return so.cells_per_task;
  return (cells + so.max_array_size - 1) / so.max_array_size;
}

// The #SBATCH lines and the task's loop over its cells. The log paths are written as sbatchQuote writes them
// (in double quotes, % doubled); everything bash reads is shellQuote'd.
std::string slurmScript(const SlurmOptions& so, const SlurmJob& job, const std::string& exe,
                        const std::string& data) {
  const std::size_t per_task = cellsPerTask(so, job.cells), tasks = (job.cells + per_task - 1) / per_task;
  const std::string logs_q = sbatchPath("--out", job.out, logsFolder(job));
  std::string t = "#!/bin/bash\n# pavtrainer batch: " + job.name + " (" + job.hash + "), " +
                  std::to_string(job.cells) + " cells, " + std::to_string(per_task) + " per array task, " +
                  std::to_string(tasks) + " tasks (docs/studies.md). Submit: sbatch " + shellQuote(job.file) +
                  "\n";
  t += "#SBATCH --job-name=pav-" + slurmValue("name", job.name) + "\n";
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
  t += "export PAVTRAINER_DATA=" + shellQuote(data) + "\n";
  t += "PAVTRAINER=" + shellQuote(exe) + "\n";
  t += "first=$(( SLURM_ARRAY_TASK_ID * " + std::to_string(per_task) + " ))\n";
  t += "last=$(( first + " + std::to_string(per_task - 1) + " ))\n";
  t += "if (( last > " + std::to_string(job.cells - 1) + " )); then last=" + std::to_string(job.cells - 1) +
       "; fi\n";
  t += "rc=0\nfor (( i = first; i <= last; i++ )); do\n  \"$PAVTRAINER\" " + job.command +
       " --index \"$i\" || rc=$?\ndone\nexit $rc\n";
  return t;
}

void writeSlurm(const SlurmOptions& so, const SlurmJob& job,
                const std::vector<std::pair<std::string, std::string>>& inputs) {
  checkSlurmOptions(so);
  sbatchPath("--out", job.out, logsFolder(job));
  checkScriptFile(job, inputs);
  const std::size_t per_task = cellsPerTask(so, job.cells), tasks = (job.cells + per_task - 1) / per_task;
  if (per_task != so.cells_per_task)
    std::printf(
        "cells/task   %zu (raised from %zu: %zu cells in at most %zu array tasks, --max-array-size)\n",
        per_task, so.cells_per_task, job.cells, so.max_array_size);
  const std::string exe = fs::canonical("/proc/self/exe").string();
  const std::string data = taskData(so);
  fs::create_directories(logsFolder(job));
  recordings::writeFileAtomically(job.file, slurmScript(so, job, exe, data));
  chmod(job.file.c_str(), 0755);
  std::printf("sbatch       %s (%zu array tasks of %zu cells): sbatch %s\n", job.file.c_str(), tasks,
              per_task, shellQuote(job.file).c_str());
}

}  // namespace pav::study

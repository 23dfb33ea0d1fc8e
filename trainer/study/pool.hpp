// The one pool of worker processes: a batch's cells (--jobs) and the safety suite's shares (safety --jobs).
// Each task runs in a forked copy of this process (no program load, no second parse: about 0.1 s a cell
// saved), at most `jobs` at a time, started in task order. SIGINT, SIGTERM or SIGHUP to the parent: no new
// task starts, the running ones get SIGTERM (they die as a preempted task does) and are reaped, and the pool
// returns the signal; a task also dies with its parent (PR_SET_PDEATHSIG), so a parent killed by SIGKILL
// leaves no orphan running on. Fork only from a single-threaded process (nothing may have started a thread).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace pav::study {

/// How a task ended, as the parent reaps it.
struct TaskEnd {
  std::size_t task = 0;   // in [0, count)
  pid_t pid = 0;          // its process (gone now)
  int status = 0;         // waitpid's status
  bool stopping = false;  // a stop signal had come by the time it was reaped
  std::string output;     // its standard output, with PoolOptions::capture_output
  bool ok() const;        // exited with status 0
  int exitCode() const;   // its exit status, or 128 + the signal that killed it
};

struct PoolOptions {
  std::size_t jobs = 1;  // tasks at once
  // A task's standard output read back into TaskEnd::output (through a pipe, read while it runs), or thrown
  // away (/dev/null). Standard error is always the parent's.
  bool capture_output = false;
};

struct PoolResult {
  int signal = 0;           // the stop signal that ended the pool early, 0 if none
  std::size_t started = 0;  // tasks started; the rest never ran
};

/// Runs tasks 0 .. count-1. In the child: run(task), whose return is the exit status; a
/// recordings::ConfigError thrown is exit 2, any other exception exit 1, its message on standard error. In
/// the parent: ended(...) as each task is reaped. The stop signals are caught for as long as this runs.
PoolResult runPool(std::size_t count, const PoolOptions& options, const std::function<int(std::size_t)>& run,
                   const std::function<void(const TaskEnd&)>& ended);

/// One program run to its end (no shell: argv[0] found on the PATH, the rest its arguments), its standard
/// output and error into the file log. Its exit status, 128 + the signal that killed it, or -1 where the
/// program cannot be started (not installed).
int runProgram(const std::vector<std::string>& argv, const std::string& log);

}  // namespace pav::study

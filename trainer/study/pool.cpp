#include "trainer/study/pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <stdio_ext.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "recordings/scenario/config_error.hpp"

namespace pav::study {
namespace {

// The signals that stop the pool's parent, caught for as long as the pool runs.
volatile std::sig_atomic_t g_stop_signal = 0;  // the only global: a signal handler's flag

class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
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
  // In a forked task: the default actions again (the task dies of the signal, its leftovers kept).
  static void restoreDefaults() {
    for (const int sig : kSignals) std::signal(sig, SIG_DFL);
  }

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> old_{};
};

// A running task as the parent sees it: its output's pipe (-1: none, or read to its end) and what came.
struct Running {
  std::size_t task = 0;
  int fd = -1;
  std::string output;
};

// The forked child: the task, then _exit with its status (no destructor of the parent's objects runs).
[[noreturn]] void runChild(std::size_t task, pid_t parent, const int (&pipe_fds)[2],
                           const std::function<int(std::size_t)>& run) {
  StopSignals::restoreDefaults();
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(128 + SIGTERM);  // the parent died before prctl
  __fpurge(stdout);  // what the parent had not written yet is the parent's to write
  if (pipe_fds[1] >= 0) {
    close(pipe_fds[0]);
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[1]);
  } else if (const int devnull = open("/dev/null", O_WRONLY); devnull >= 0) {
    dup2(devnull, STDOUT_FILENO);
  }
  int rc = 1;
  try {
    rc = run(task);
  } catch (const recordings::ConfigError& e) {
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

pid_t startTask(std::size_t task, pid_t parent, bool capture, const std::function<int(std::size_t)>& run,
                Running& started) {
  int fds[2] = {-1, -1};
  if (capture && pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) {
    const int err = errno;
    if (capture) {
      close(fds[0]);
      close(fds[1]);
    }
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) runChild(task, parent, fds, run);
  if (capture) close(fds[1]);
  started = {task, fds[0], {}};
  return pid;
}

// One read of a task's pipe; at its end (or an error) the pipe is closed.
void readSome(Running& r) {
  char buf[65536];
  const ssize_t n = read(r.fd, buf, sizeof buf);
  if (n > 0) {
    r.output.append(buf, static_cast<std::size_t>(n));
  } else if (n == 0 || errno != EINTR) {
    close(r.fd);
    r.fd = -1;
  }
}

// Up to 20 ms for the tasks' output (a full pipe would stop its task), or a sleep of 20 ms when there is none
// to read: the reaping is polled, so a signal between the loop's checks and the wait is seen within 20 ms.
void awaitOutput(std::map<pid_t, Running>& running) {
  std::vector<pollfd> polls;
  for (const auto& [pid, r] : running)
    if (r.fd >= 0) polls.push_back({r.fd, POLLIN, 0});
  if (polls.empty()) {
    usleep(20000);
    return;
  }
  if (poll(polls.data(), polls.size(), 20) <= 0) return;  // a signal (EINTR): the loop looks at it
  for (auto& [pid, r] : running) {
    for (const auto& p : polls)
      if (p.fd == r.fd && (p.revents & (POLLIN | POLLHUP | POLLERR))) readSome(r);
  }
}

}  // namespace

bool TaskEnd::ok() const {
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

int TaskEnd::exitCode() const {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

PoolResult runPool(std::size_t count, const PoolOptions& options, const std::function<int(std::size_t)>& run,
                   const std::function<void(const TaskEnd&)>& ended) {
  std::fflush(stdout);  // what was printed before the tasks is out before theirs
  std::fflush(stderr);
  StopSignals stop;
  const pid_t parent = getpid();
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while ((next < count && !stop.signal()) || !running.empty()) {
    if (stop.signal()) {
      for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    }
    while (!stop.signal() && next < count && running.size() < options.jobs) {
      Running r;
      const pid_t pid = startTask(next, parent, options.capture_output, run, r);
      running.emplace(pid, std::move(r));
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid == 0) {
      awaitOutput(running);
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    while (it->second.fd >= 0) readSome(it->second);  // the task is gone: the rest of its output is there
    TaskEnd end;
    end.task = it->second.task;
    end.pid = pid;
    end.status = status;
    end.stopping = stop.signal() != 0;
    end.output = std::move(it->second.output);
    running.erase(it);
    ended(end);
  }
  return {stop.signal(), next};
}

int runProgram(const std::vector<std::string>& argv, const std::string& log) {
  if (argv.empty()) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace pav::study

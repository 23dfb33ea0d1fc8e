// The process pool (trainer/study/pool.hpp) in this process: every task runs once in its own process, at most
// `jobs` at a time, its output read back; exit statuses and exceptions as the parent sees them; a stop
// signal stops the running tasks and starts no more.
#include "trainer/study/pool.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "recordings/scenario/config_error.hpp"

namespace {
namespace fs = std::filesystem;
using pav::study::PoolOptions;
using pav::study::runPool;
using pav::study::TaskEnd;

}  // namespace

TEST_CASE("pool: each task once in its own process, its output back, never more than jobs at once",
          "[functional]") {
  const auto dir = fs::temp_directory_path() / ("pav_pool_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::map<std::size_t, TaskEnd> ends;
  // Each task holds a file of its own while it runs and counts the others' (a folder both see).
  const auto pool = runPool(
      6, PoolOptions{2, true},
      [&](std::size_t k) {
        const auto mine = dir / ("running." + std::to_string(k));
        std::FILE* f = std::fopen(mine.c_str(), "w");
        std::fclose(f);
        usleep(100000);
        std::size_t running = 0;
        for (const auto& e : fs::directory_iterator(dir))
          running += e.path().filename().string().rfind("running.", 0) == 0;
        fs::remove(mine);
        std::printf("task %zu of pid %d, %zu running\n", k, static_cast<int>(getpid()), running);
        return 0;
      },
      [&](const TaskEnd& end) { ends[end.task] = end; });
  CHECK(pool.signal == 0);
  CHECK(pool.started == 6);
  REQUIRE(ends.size() == 6);
  std::set<pid_t> pids;
  for (const auto& [k, end] : ends) {
    CHECK(end.ok());
    CHECK_FALSE(end.stopping);
    CHECK(end.pid != getpid());
    pids.insert(end.pid);
    INFO(end.output);
    CHECK(end.output.rfind("task " + std::to_string(k) + " of pid " + std::to_string(end.pid) + ", ", 0) ==
          0);
    const auto n = std::stoul(end.output.substr(end.output.rfind(", ") + 2));
    CHECK(n >= 1);
    CHECK(n <= 2);
  }
  CHECK(pids.size() == 6);
}

TEST_CASE(
    "pool: a task's status, a ConfigError as exit 2, another exception as exit 1, its output thrown away",
    "[functional]") {
  std::map<std::size_t, TaskEnd> ends;
  const auto pool = runPool(
      4, PoolOptions{3, false},
      [](std::size_t k) -> int {
        std::printf("not captured\n");
        if (k == 1) return 3;
        if (k == 2) throw pav::recordings::ConfigError("(test)", "field", "value", "is refused");
        if (k == 3) throw std::runtime_error("broken");
        return 0;
      },
      [&](const TaskEnd& end) { ends[end.task] = end; });
  CHECK(pool.signal == 0);
  REQUIRE(ends.size() == 4);
  CHECK(ends[0].ok());
  CHECK(ends[1].exitCode() == 3);
  CHECK(ends[2].exitCode() == 2);
  CHECK(ends[3].exitCode() == 1);
  for (const auto& [k, end] : ends) CHECK(end.output.empty());
}

TEST_CASE("pool: SIGTERM to the parent stops the running task (SIGTERM), starts no more, returns the signal",
          "[functional]") {
  std::map<std::size_t, TaskEnd> ends;
  const auto pool = runPool(
      5, PoolOptions{2, false},
      [](std::size_t k) {
        if (k > 0) sleep(30);  // stopped long before
        return 0;
      },
      [&](const TaskEnd& end) {
        ends[end.task] = end;
        if (end.task == 0) kill(getpid(), SIGTERM);
      });
  CHECK(pool.signal == SIGTERM);
  CHECK(pool.started == 2);
  REQUIRE(ends.size() == 2);
  CHECK(ends[0].ok());
  CHECK(ends[1].stopping);
  CHECK(ends[1].exitCode() == 128 + SIGTERM);
}

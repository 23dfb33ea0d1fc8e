#include "recordings/session/session.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "recordings/session/atomic_file.hpp"

TEST_CASE("a session file holds header, frames, events and summary, absent values as null", "[functional]") {
  pav::recordings::Session s;
  s.software_version = "test";
  s.frames.resize(3);
  s.frames[1].tick = 5;
  s.frames[1].t_s = 0.005;
  s.frames[1].closest_point_m = 1.25;
  s.frames[2].F_rep_B.x() = std::numeric_limits<double>::quiet_NaN();  // must not appear as a number
  s.events.push_back({5, 0.005, "soi_enter", "3 points"});
  const std::string text = pav::recordings::sessionJson(s);
  CHECK(text.find("NaN") == std::string::npos);
  CHECK(text.find("\"format\": \"pavtrainer-session\"") != std::string::npos);
  CHECK(text.find("\"closest_point\":1.25") != std::string::npos);
  CHECK(text.find("\"closest_point\":null") != std::string::npos);
  CHECK(text.find("\"f_rep\":[null,0,0]") != std::string::npos);
  CHECK(text.find("\"type\":\"soi_enter\"") != std::string::npos);
  // Frames are one per line: 3 frame lines start with {"tick"
  std::istringstream lines(text);
  int frame_lines = 0;
  for (std::string line; std::getline(lines, line);) frame_lines += line.rfind("{\"tick\"", 0) == 0;
  CHECK(frame_lines == 3);
}

TEST_CASE("atomic writes leave the old file intact on failure and no temporary behind", "[functional]") {
  const auto dir = std::filesystem::temp_directory_path() / "pav_atomic_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "s.json").string();
  pav::recordings::writeFileAtomically(path, "first");
  pav::recordings::writeFileAtomically(path, "second");
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  CHECK(content == "second");
  CHECK_THROWS_WITH(pav::recordings::writeFileAtomically((dir / "missing" / "s.json").string(), "x"),
                    Catch::Contains("missing/s.json"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);
}

TEST_CASE("atomic writes: a dead process's temporary is removed, a signal removes the live one",
          "[functional]") {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("pav_atomic_signal." + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto path = (dir / "s.json").string();
  // A process killed while writing s.json (kill -9 cannot be caught) left s.json.tmp.PID: the next write of
  // s.json removes it; a live process's temporary (this one's pid) is kept.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const auto stale = path + ".tmp." + std::to_string(dead), other = (dir / "t.json.tmp.1").string();
  std::ofstream(stale) << "half";
  std::ofstream(other) << "another file's";
  pav::recordings::writeFileAtomically(path, "whole");
  CHECK(!fs::exists(stale));
  CHECK(fs::exists(other));
  // SIGTERM while a writer is open (recover's long assembly): its temporary goes, the process dies of it.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    pav::recordings::removeTemporariesOnSignals();
    pav::recordings::AtomicFileWriter w((dir / "big.json").string());
    w.write("part of it");
    std::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(!fs::exists((dir / "big.json").string() + ".tmp." + std::to_string(child)));
  CHECK(!fs::exists(dir / "big.json"));
  fs::remove_all(dir);
}

// Sessions of any length: the peak memory (getrusage ru_maxrss of a child process) and the write time of a
// long recorded session, the way `fly --record` records it before (every frame held, the file built as one
// string: the writer before the journal streamed) and after (frames streamed to the journal, the file
// assembled from it), each in a fresh child process of this program, in the same run.
//
//   session_memory [--duration S]      (default 3600: one hour at the 200 Hz control rate)
//
// The flight: assets/scenarios/paper-headon.json (points sensor, the cruise pilot flies on past the cube).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "input/cruise_pilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/journal.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Wall time of the last frame: what follows it is the writing of the session.
struct LastFrame final : pav::trainer::SessionComponent {
  void onFrame(const pav::recordings::Frame&) override { at = Clock::now(); }
  Clock::time_point at = Clock::now();
};

/// The journal as runRecorded fed it before (and still does).
struct ToJournal final : pav::trainer::SessionComponent {
  explicit ToJournal(pav::recordings::Journal& j) : journal(j) {}
  void onFrame(const pav::recordings::Frame& f) override { journal.frame(f); }
  void onEvent(const pav::recordings::Event& e) override { journal.event(e); }
  pav::recordings::Journal& journal;
};

// One recording in this (child) process; prints "frames fly_s write_s bytes".
int child(const std::string& mode, double duration_s, const std::string& path) {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = duration_s;
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  LastFrame last;
  const auto start = Clock::now();
  std::size_t frames = 0;
  if (mode == "held") {
    // Before: runRecorded before the journal streamed (journal while flying, every frame in the session,
    // sessionJson).
    const auto world = pav::trainer::buildWorld(sc);
    const auto sensor = pav::trainer::makeSensor(sc, world);
    pav::recordings::Journal journal(path + ".journal", pav::trainer::sessionHeader(sc, &pilot, *sensor));
    ToJournal to_journal(journal);
    std::vector<pav::trainer::SessionComponent*> components{&to_journal, &last};
    auto session = pav::trainer::runSession(sc, world, pilot, *sensor, components);
    pav::trainer::stamp(session, {}, pav::trainer::utcNow());
    pav::recordings::writeFileAtomically(path, pav::recordings::sessionJson(session));
    journal.finishAndRemove();
    frames = session.frames.size();
  } else {
    // After: runRecorded as fly calls it.
    pav::trainer::RecordedRequest rq;
    rq.scenario = sc;
    rq.pilot = &pilot;
    rq.record_path = path;
    rq.handle_signals = false;
    rq.components = {&last};
    frames = pav::trainer::runRecorded(rq).frames;
  }
  const auto end = Clock::now();
  std::printf("%zu %.3f %.3f %llu\n", frames, seconds(start, last.at), seconds(last.at, end),
              static_cast<unsigned long long>(std::filesystem::file_size(path)));
  return 0;
}

struct Run {
  std::size_t frames = 0;
  double fly_s = 0, write_s = 0;
  unsigned long long bytes = 0;
  long max_rss_kb = 0;
};

Run measure(const char* self, const std::string& mode, double duration_s, const std::string& path) {
  int out[2];
  if (::pipe(out) != 0) std::exit(1);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    const std::string d = std::to_string(duration_s);
    ::execl(self, self, "--child", mode.c_str(), d.c_str(), path.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ::close(out[1]);
  std::string text;
  char buf[256];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  ::close(out[0]);
  int status = 0;
  rusage ru{};
  ::wait4(pid, &status, 0, &ru);
  Run r;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
      std::sscanf(text.c_str(), "%zu %lf %lf %llu", &r.frames, &r.fly_s, &r.write_s, &r.bytes) != 4) {
    std::fprintf(stderr, "session_memory: the %s child failed (status %d)\n", mode.c_str(), status);
    std::exit(1);
  }
  r.max_rss_kb = ru.ru_maxrss;  // kB on Linux
  std::filesystem::remove(path);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--child") return child(argv[2], std::atof(argv[3]), argv[4]);
  double duration_s = 3600.0;
  if (argc == 3 && std::string(argv[1]) == "--duration") duration_s = std::atof(argv[2]);
  const auto dir =
      std::filesystem::temp_directory_path() / ("pav_session_memory_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Run before = measure(argv[0], "held", duration_s, (dir / "held.json").string());
  const Run after = measure(argv[0], "streamed", duration_s, (dir / "streamed.json").string());
  std::filesystem::remove_all(dir);
  std::printf("session_memory: paper-headon, %.0f s at 200 Hz: %zu frames, %.1f MB session file\n",
              duration_s, after.frames, static_cast<double>(after.bytes) / 1e6);
  std::printf("%-44s %14s %9s %10s\n", "recording", "peak RSS [MB]", "fly [s]", "write [s]");
  for (const auto& [name, r] : {std::pair{"before: frames held, file built as one string", before},
                                std::pair{"after: frames streamed, file from the journal", after}}) {
    std::printf("%-44s %14.1f %9.2f %10.2f\n", name, static_cast<double>(r.max_rss_kb) / 1024.0, r.fly_s,
                r.write_s);
  }
  std::printf("after / before: peak memory %.3f, write time %.3f (target: peak <= 200 MB)\n",
              static_cast<double>(after.max_rss_kb) / static_cast<double>(before.max_rss_kb),
              after.write_s / before.write_s);
  if (after.frames != before.frames || after.bytes != before.bytes) {
    std::printf("session_memory: the two recordings differ (%zu/%zu frames, %llu/%llu bytes)\n",
                before.frames, after.frames, before.bytes, after.bytes);
    return 1;
  }
  return 0;
}

// The lesson component in a real flight (live state, the result in the summary, the header, the same
// result read back), the debrief's statistics against a hand-computed trace, and the progress bar: nothing on
// a pipe or a file, its line on a pseudo-terminal.
#include "trainer/session/lesson.hpp"

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/json/schema_validator.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/recorded.hpp"

namespace {

using namespace pav;

std::string drain(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  return out;
}

// A fake wall clock: 0.5 s per reading.
struct Clock {
  double now = 100.0;
  double operator()() { return now += 0.5; }
};

void feed(trainer::ProgressBar& bar) {
  recordings::Frame f;
  for (int i = 1; i <= 10; ++i) {
    f.t_s = 3.0 * i;
    bar.onFrame(f);
  }
  bar.onSessionEnd(false);
}

}  // namespace

TEST_CASE("the progress bar writes nothing to a pipe or a file", "[unit]") {
  int p[2];
  REQUIRE(pipe(p) == 0);
  Clock clock;
  trainer::ProgressBar bar(p[1], 30.0, std::ref(clock));
  REQUIRE_FALSE(bar.active());
  feed(bar);
  close(p[1]);
  REQUIRE(drain(p[0]).empty());
  close(p[0]);
  std::FILE* file = std::tmpfile();
  trainer::ProgressBar to_file(fileno(file), 30.0, std::ref(clock));
  feed(to_file);
  REQUIRE(std::ftell(file) == 0);
  REQUIRE(lseek(fileno(file), 0, SEEK_END) == 0);
  std::fclose(file);
}

TEST_CASE("the progress bar draws its line on a terminal", "[unit]") {
  int master = -1, slave = -1;
  REQUIRE(openpty(&master, &slave, nullptr, nullptr, nullptr) == 0);
  Clock clock;
  trainer::ProgressBar bar(slave, 30.0, std::ref(clock));
  REQUIRE(bar.active());
  feed(bar);
  const std::string out = drain(master);
  close(slave);
  close(master);
  INFO(out);
  // Redrawn in place (carriage returns), a last line ending the bar. Frame 1 at t = 3 s: 1 s of wall time
  // since the start (two readings of 0.5 s), so x3.0 and 27 s left at 3x: 0:09.
  REQUIRE(out.find("\r    3.0 / 30.0 s [##..................]  10%  x   3.0 real time  ETA 0:09") !=
          std::string::npos);
  const std::regex line(
      R"(\r +[0-9]+\.[0-9] / 30\.0 s \[[#.]{20}\] +[0-9]+%  x +[0-9]+\.[0-9] real time  ETA [0-9]+:[0-9]{2})");
  const auto n = std::distance(std::sregex_iterator(out.begin(), out.end(), line), std::sregex_iterator());
  REQUIRE(n == 11);  // every frame (the fake clock moves 0.5 s between them) and the last line
  REQUIRE(out.find("30.0 / 30.0 s [####################] 100%") != std::string::npos);
  REQUIRE(out.back() == '\n');
}

TEST_CASE("progressLine before any time has passed", "[unit]") {
  REQUIRE(trainer::progressLine(0.0, 60.0, 0.0) ==
          "    0.0 / 60.0 s [....................]   0%  x   - real time  ETA -:--");
}

TEST_CASE("the debrief: speed, distance and time in the field of a hand-built trace", "[unit]") {
  recordings::Scenario sc;
  std::vector<recordings::Frame> frames;
  // 1 s at 200 Hz along x at 2 m/s, climbing to 3 m; points in the SOI over [0.25, 0.5) s; traffic 9 m away.
  for (int i = 0; i <= 200; ++i) {
    recordings::Frame f;
    f.tick = 5 * i;
    f.t_s = i / 200.0;
    f.p_WB = Eigen::Vector3d(2.0 * f.t_s, 0, 1.0 + 2.0 * f.t_s);
    f.v_WB_W = Eigen::Vector3d(2.0, 0, 2.0);
    f.n_in_soi = f.t_s >= 0.25 && f.t_s < 0.5 ? 3 : 0;
    f.pilot.pitch_rad = 0.3;
    f.avoidance.pitch_rad = f.n_in_soi ? -0.1 : 0.0;
    f.extra.push_back({"traffic.separation", 9.0 + f.t_s});
    frames.push_back(f);
  }
  const auto s = recordings::summarize(sc, frames, {}, "completed");
  const auto& d = s.debrief;
  CHECK(d.max_speed_mps == Approx(std::sqrt(8.0)));
  CHECK(d.max_altitude_m == Approx(3.0));
  CHECK(d.distance_m == Approx(std::sqrt(8.0)));  // (2, 0, 2) m in a straight line
  CHECK(d.flight_time_s == Approx(1.0));
  CHECK(d.time_in_field_s == Approx(0.25));
  CHECK(d.closest_traffic_m == Approx(9.0));
  CHECK_FALSE(d.closest_approach_m);
  // 0.25 s of 0.1 against 1 s of 0.3 (the last frame weighs like the one before it: 201 frames of 5 ms).
  CHECK(d.assist_authority_share == Approx(s.metrics.assist_share));
  CHECK(d.assist_authority_share == Approx(0.025 / (0.025 + 0.3 * 1.005)).epsilon(1e-3));
  // The streaming summary gives the same bits.
  recordings::RunningSummary running(sc);
  for (const auto& f : frames) running.frame(f);
  const auto r = running.summary("completed").debrief;
  CHECK(r.max_speed_mps == d.max_speed_mps);
  CHECK(r.distance_m == d.distance_m);
  CHECK(r.time_in_field_s == d.time_in_field_s);
  CHECK(r.assist_authority_share == d.assist_authority_share);
  CHECK(r.closest_traffic_m == d.closest_traffic_m);
}

TEST_CASE("the debrief's distance leaves out a reset's jump back to the start", "[unit]") {
  recordings::Scenario sc;
  sc.initial_position_W = Eigen::Vector3d(0, 0, 2);
  std::vector<recordings::Frame> frames;
  // 1 m a frame along x for 5 frames, reset (the frame of the reset is at the start, 5 m back), 3 m more.
  for (int i = 0; i <= 9; ++i) {
    recordings::Frame f;
    f.tick = i;
    f.t_s = i / 200.0;
    f.p_WB = sc.initial_position_W + Eigen::Vector3d(i <= 5 ? i : i - 6, 0, 0);
    frames.push_back(f);
  }
  const std::vector<recordings::Event> reset{{6, 0.03, "vehicle_reset", "back to the start"}};
  // Oracle: the flown steps by hand, 5 m then 3 m.
  CHECK(recordings::summarize(sc, frames, reset, "completed").debrief.distance_m == Approx(8.0));
  CHECK(recordings::summarize(sc, frames, {}, "completed").debrief.distance_m == Approx(13.0));  // no reset
  recordings::RunningSummary running(sc);  // frames first, the events at the end (as the runner feeds it)
  for (const auto& f : frames) running.frame(f);
  running.event(reset.front());
  CHECK(running.summary("completed").debrief.distance_m == Approx(8.0));
}

TEST_CASE("a lesson flown through runRecorded: live state, header, summary, read back the same",
          "[functional]") {
  const auto spec = recordings::loadLesson(PAV_SOURCE_DIR "/assets/lessons/first-gates.json");
  auto sc = recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/lesson-first-gates.json");
  trainer::applyLesson(spec, sc);
  const auto choice =
      trainer::parsePilotChoice("script:" PAV_SOURCE_DIR "/assets/pilots/airway-autopilot.json");
  input::SdlEventPump sdl;
  const auto pilot = trainer::makePilot(choice, sc, {}, sdl, sc.seed);
  trainer::LessonCheck check(spec, sc);
  // The HUD's view of it, sampled as the session runs.
  struct Watch final : trainer::SessionComponent {
    const trainer::LessonCheck* check = nullptr;
    int max_gates = 0;
    std::string verdict_at_end;
    void onFrame(const recordings::Frame&) override {
      const auto l = check->live();
      max_gates = std::max(max_gates, l.gates_passed);
      verdict_at_end = l.verdict;
    }
  } watch;
  watch.check = &check;
  const auto path = (std::filesystem::temp_directory_path() / "pav_lesson_run_test.json").string();
  trainer::RecordedRequest rq;
  rq.scenario = sc;
  rq.pilot = pilot.get();
  rq.components = {&check, &watch};
  rq.lesson = &check;
  rq.record_path = path;
  rq.overwrite = true;
  rq.handle_signals = false;
  const auto result = trainer::runRecorded(rq);
  REQUIRE(result.session.summary.lesson);
  const auto& live = *result.session.summary.lesson;
  INFO(live.reasons.size());
  REQUIRE(live.passed);
  REQUIRE(live.gates_passed == 3);
  REQUIRE(watch.max_gates == 3);
  REQUIRE(watch.verdict_at_end == "done");
  const auto back = recordings::readSession(path);
  REQUIRE(back.lesson_json == spec.json);
  REQUIRE(back.summary.lesson);
  REQUIRE(back.summary.lesson->score == live.score);
  REQUIRE(back.summary.lesson->reasons == live.reasons);
  REQUIRE(back.summary.debrief.distance_m == result.session.summary.debrief.distance_m);
  REQUIRE(back.summary.debrief.distance_m > 55.0);
  // The file validates against the schema, header lesson and summary lesson included.
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  REQUIRE(j["header"]["lesson"]["content"]["name"] == "first-gates");
  REQUIRE(j["summary"]["lesson"]["passed"] == true);
  const test::SchemaValidator v;
  INFO(v.errors(j));
  REQUIRE(v.errors(j).empty());
  std::filesystem::remove(path);
}

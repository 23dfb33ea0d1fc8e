// The recorded session as fly, experiment and a batch cell run it: journal, stamping, refusal before writing.
#include "trainer/session/recorded.hpp"

#include <signal.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/version/version.hpp"

namespace fs = std::filesystem;

namespace {

pav::recordings::Scenario headon(double duration_s) {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = duration_s;
  return sc;
}

fs::path scratch(const char* name) {
  const fs::path dir = fs::temp_directory_path() / "pav_recorded_test";
  fs::create_directories(dir);
  fs::remove(dir / name);
  fs::remove(dir / (std::string(name) + ".journal"));  // a crashed earlier run's journal would block the run
  return dir / name;
}

// A request to fly `sc` with `pilot`, recording to `out`, the signals left to the test runner.
pav::trainer::RecordedRequest recordTo(const pav::recordings::Scenario& sc, pav::input::Pilot& pilot,
                                       const fs::path& out) {
  pav::trainer::RecordedRequest rq;
  rq.scenario = sc;
  rq.pilot = &pilot;
  rq.record_path = out.string();
  rq.handle_signals = false;
  return rq;
}

/// Counts the journal's lines while the session runs: the journal is written as the session flies.
struct JournalWatcher final : pav::trainer::SessionComponent {
  explicit JournalWatcher(fs::path p) : path(std::move(p)) {}
  void onFrame(const pav::recordings::Frame&) override { seen_journal = seen_journal || fs::exists(path); }
  fs::path path;
  bool seen_journal = false;
};

}  // namespace

TEST_CASE("runRecorded: the session is written, the journal existed while flying and is gone after",
          "[functional]") {
  const auto out = scratch("headon.json");
  const auto sc = headon(1.0);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  JournalWatcher watcher(out.string() + ".journal");
  auto rq = recordTo(sc, pilot, out);
  rq.stamp = {"paper-headon.json", "P7", "assist", {}, {}, std::nullopt};
  rq.components = {&watcher};
  const auto result = pav::trainer::runRecorded(rq);
  CHECK(watcher.seen_journal);
  CHECK_FALSE(fs::exists(out.string() + ".journal"));
  REQUIRE(fs::exists(out));
  const auto back = pav::recordings::readSession(out.string());
  CHECK(result.session.frames.empty());  // not kept: the session streamed to disk
  CHECK(result.frames == 201);
  CHECK(back.frames.size() == 201);
  CHECK(back.participant == "P7");
  CHECK(back.condition == "assist");
  CHECK(back.scenario_path == "paper-headon.json");
  CHECK(back.software_commit == pav::trainer::kCommit);
  CHECK(back.pilot == "cruise");
  CHECK(back.summary.status == "completed");
}

TEST_CASE("runRecorded without a pilot runs the experiment on the tripod, optical axes recorded",
          "[functional]") {
  auto sc = headon(0.5);
  sc.sensor.rig.rpy_deg.setZero();
  pav::trainer::RecordedRequest rq;
  rq.scenario = sc;
  rq.handle_signals = false;
  rq.keep_frames = true;
  const auto result = pav::trainer::runRecorded(rq);
  const auto& s = result.session;
  CHECK(s.pilot == pav::trainer::kNoPilot);
  REQUIRE_FALSE(s.frames.empty());
  for (const auto& f : s.frames) {
    REQUIRE(f.F_rep_C);
    REQUIRE(f.control_C);
    CHECK(f.p_WB == sc.initial_position_W);  // nothing flies
    CHECK(f.total.thrust_n == f.avoidance.thrust_n);
  }
}

TEST_CASE("runRecorded refuses an obstacle the points sensor cannot see, before writing anything",
          "[functional]") {
  const auto out = scratch("blind.json");
  auto sc = headon(1.0);
  sc.obstacles.front().n_points = 0;
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  auto rq = recordTo(sc, pilot, out);
  rq.stamp.scenario_path = "blind-scenario.json";
  try {
    pav::trainer::runRecorded(rq);
    FAIL("no error");
  } catch (const pav::recordings::ConfigError& e) {
    const std::string what = e.what();
    CHECK(what.find("blind-scenario.json") != std::string::npos);
    CHECK(what.find("obstacles[0].points") != std::string::npos);
  }
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out.string() + ".journal"));
}

namespace {

/// The person at the keyboard: Ctrl-C once, at a given tick.
struct CtrlC final : pav::trainer::SessionComponent {
  explicit CtrlC(std::int64_t at) : at_tick(at) {}
  void onFrame(const pav::recordings::Frame& f) override {
    if (f.tick >= at_tick && !sent) {
      sent = true;
      std::raise(SIGINT);
    }
  }
  std::int64_t at_tick;
  bool sent = false;
};

extern "C" void testHandler(int) {}

}  // namespace

TEST_CASE("runRecorded: Ctrl-C ends the session as aborted, written, journal gone, handlers put back",
          "[functional]") {
  struct sigaction mine {};
  mine.sa_handler = testHandler;
  sigemptyset(&mine.sa_mask);
  struct sigaction before {};
  sigaction(SIGINT, &mine, &before);

  const auto out = scratch("ctrl-c.json");
  const auto sc = headon(5.0);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  CtrlC person(1000);  // t = 1 s
  auto rq = recordTo(sc, pilot, out);
  rq.handle_signals = true;
  rq.components = {&person};
  const auto result = pav::trainer::runRecorded(rq);
  CHECK(result.signal == SIGINT);
  CHECK(result.session.summary.status == "aborted");
  CHECK_FALSE(fs::exists(out.string() + ".journal"));
  const auto back = pav::recordings::readSession(out.string());
  CHECK(back.summary.status == "aborted");
  REQUIRE(back.frames.size() == result.frames);
  CHECK(back.frames.back().tick == 1000);  // the tick that saw it is the last one

  struct sigaction now {};
  sigaction(SIGINT, nullptr, &now);
  CHECK(now.sa_handler == testHandler);  // what was there before, not SIG_DFL
  sigaction(SIGINT, &before, nullptr);
}

TEST_CASE("runRecorded streams to disk the bytes an in-memory session would write", "[functional]") {
  // Oracle: the same flight holding its frames, written by the in-memory writer (sessionJson).
  const auto sc = headon(4.0);
  std::string files[2];
  for (int keep = 0; keep < 2; ++keep) {
    const auto out = scratch(keep ? "kept.json" : "streamed.json");
    pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
    auto rq = recordTo(sc, pilot, out);
    rq.keep_frames = keep == 1;
    auto result = pav::trainer::runRecorded(rq);
    std::ifstream in(out, std::ios::binary);
    files[keep].assign(std::istreambuf_iterator<char>(in), {});
    if (keep) {
      CHECK(files[keep] == pav::recordings::sessionJson(result.session));
      CHECK(result.session.frames.size() == result.frames);
    }
  }
  // The two runs may straddle a second: created_utc is the one wall-clock value.
  const auto masked = [](std::string text) {
    const auto at = text.find("\"created_utc\"");
    return text.erase(at, text.find('\n', at) - at);
  };
  CHECK(masked(files[0]) == masked(files[1]));
}

TEST_CASE("runRecorded keeps an existing session and a crash's journal for every caller", "[functional]") {
  const auto out = scratch("kept-by-policy.json");
  const auto journal = out.string() + ".journal";
  const auto sc = headon(0.5);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  auto rq = recordTo(sc, pilot, out);
  { std::ofstream(journal) << "a crash's journal\n"; }
  CHECK_THROWS_WITH(pav::trainer::runRecorded(rq), Catch::Contains("pavtrainer recover"));
  CHECK_FALSE(fs::exists(out));
  {
    std::ifstream in(journal);
    std::string line;
    std::getline(in, line);
    CHECK(line == "a crash's journal");  // not a byte lost
  }
  fs::remove(journal);
  { std::ofstream(out) << "an earlier session\n"; }
  CHECK_THROWS_WITH(pav::trainer::runRecorded(rq), Catch::Contains("--overwrite"));
  rq.overwrite = true;
  pav::trainer::runRecorded(rq);
  CHECK(pav::recordings::readSession(out.string()).frames.size() == 101);
}

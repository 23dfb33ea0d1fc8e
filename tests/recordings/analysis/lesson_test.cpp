// Lessons: the file format's validation, and the scoring of flights with known outcomes — a pass and each
// kind of fail — on hand-built traces (the frames and events an airspace monitor records, written out
// here so each outcome is known by construction); progress over a folder of sessions.
#include "recordings/analysis/lesson.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "recordings/analysis/progress.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/scenario/config_error.hpp"

namespace {

using namespace pav::recordings;

constexpr const char* kLesson = R"({
  "format": "pavtrainer-lesson", "name": "three-gates", "order": 2, "task": "Fly the three gates.",
  "scenario": "whatever", "time_limit": 20, "assist": "off",
  "criteria": { "corridor": { "max_deviation": 1.0, "max_time_outside": 2.0 }, "min_clearance": 1.0 }
})";

Scenario scenario() {
  Scenario sc;
  sc.assist = false;
  for (int k = 1; k <= 3; ++k) {
    GateSpec g;
    g.center_W = Eigen::Vector3d(10.0 * k, 0, 5);
    g.order = k;
    sc.airspace.gates.push_back(g);
  }
  AirwaySpec a;
  a.polyline_W = {Eigen::Vector2d(0, 0), Eigen::Vector2d(40, 0)};
  sc.airspace.airways.push_back(a);
  sc.traffic.pavs.push_back(TrafficPavSpec{});
  return sc;
}

// A clean flight: 25 s at 200 Hz, inside the corridor after 0.5 s, 5 m from everything, gates at 5, 10, 15 s.
struct Trace {
  std::vector<Frame> frames;
  std::vector<Event> events;
  Trace() {
    for (int i = 0; i <= 5000; ++i) {
      Frame f;
      f.tick = i * 5;
      f.t_s = i / 200.0;
      f.clearance_m = 5.0;
      f.extra.push_back({"airway.deviation", f.t_s < 0.5 ? 0.8 : 0.0});
      frames.push_back(f);
    }
    for (int k = 1; k <= 3; ++k) gate(k, 5.0 * k, true);
  }
  void gate(int order, double t, bool in_order) {
    events.push_back({static_cast<std::int64_t>(t * 1000), t, events::kGate,
                      "gate " + std::to_string(order) +
                          (in_order ? " passed in order" : " passed out of order") +
                          ", 0.10 m right and 0.00 m above its centre"});
  }
  void lastGateAt(double t) {
    events.back().t_s = t;
    events.back().tick = static_cast<std::int64_t>(t * 1000);
  }
  void outside(double from, double to, double dev) {
    for (auto& f : frames)
      if (f.t_s >= from && f.t_s < to) f.extra[0].value = dev;
  }
  LessonResult score(const std::string& text = kLesson, const Scenario& sc = scenario(),
                     const std::string& status = "completed") const {
    LessonEvaluator e(lessonFromJson(text, "lesson.json"), sc);
    for (const auto& ev : events) e.event(ev);
    for (const auto& f : frames) e.frame(f);
    return e.result(status);
  }
};

Scenario quiet() {
  Scenario sc = scenario();
  sc.traffic = {};
  return sc;
}

const LessonCriterion& criterion(const LessonResult& r, const std::string& name) {
  for (const auto& c : r.criteria)
    if (c.name == name) return c;
  FAIL("no criterion " << name);
  return r.criteria.front();
}

bool failsOnly(const LessonResult& r, const std::string& name) {
  for (const auto& c : r.criteria)
    if (c.passed == (c.name == name)) return false;
  return !r.passed;
}

}  // namespace

TEST_CASE("a clean flight through the gates passes with every point", "[unit]") {
  const auto r = Trace().score();
  INFO(r.reasons.size());
  REQUIRE(r.passed);
  REQUIRE(r.reasons.empty());
  REQUIRE(r.gates_passed == 3);
  REQUIRE(r.gates_total == 3);
  REQUIRE(r.completion_time_s == Approx(15.0));
  // 3 gates x 10 + time limit, corridor, clearance, separation, assist x 20; no penalty.
  REQUIRE(r.max_score == Approx(130.0));
  REQUIRE(r.score == Approx(130.0));
  REQUIRE(r.criteria.size() == 6);
  // Outside the corridor before first entering it does not count.
  REQUIRE(criterion(r, "corridor").passed);
}

TEST_CASE("lesson fails: a missed gate", "[unit]") {
  Trace t;
  t.events.erase(t.events.begin() + 1);  // gate 2 never passed
  t.events.push_back({10000, 10.0, events::kGateMissed, "gate 2: crossed outside it, 7.00 m right"});
  const auto r = t.score();
  REQUIRE_FALSE(r.passed);
  REQUIRE_FALSE(criterion(r, "gates").passed);
  REQUIRE_FALSE(criterion(r, "time_limit").passed);  // not every gate by the limit
  REQUIRE(criterion(r, "gates").detail.find("gate 2 not passed") != std::string::npos);
  REQUIRE(criterion(r, "gates").points == Approx(10.0));  // gate 1 in order; gate 3 is after a gap
  REQUIRE(r.gates_passed == 2);
}

TEST_CASE("lesson fails: gates out of order", "[unit]") {
  Trace t;
  t.events.clear();
  t.gate(2, 5.0, false);
  t.gate(1, 10.0, false);
  t.gate(3, 15.0, true);
  const auto r = t.score();
  REQUIRE(failsOnly(r, "gates"));
  REQUIRE(criterion(r, "gates").detail.find("gate 2 passed out of order") != std::string::npos);
  REQUIRE(criterion(r, "gates").points == Approx(0.0));
  // Without the order rule the same flight passes.
  std::string any_order = kLesson;
  any_order.replace(any_order.find("\"corridor\""), 0, "\"gates_in_order\": false, ");
  REQUIRE(t.score(any_order).passed);
}

TEST_CASE("lesson fails: out of the corridor too far, or too long", "[unit]") {
  Trace far;
  far.outside(8.0, 8.5, 1.4);  // 0.5 s, 1.4 m out: too far
  const auto r = far.score();
  REQUIRE(failsOnly(r, "corridor"));
  REQUIRE(r.reasons.front().find("max 1.40 m outside") != std::string::npos);
  REQUIRE(r.penalties.size() == 1);
  REQUIRE(r.penalties[0].second == Approx(5.0 * 0.5).epsilon(0.02));  // 5 points a second outside
  Trace long_out;
  long_out.outside(8.0, 10.5, 0.5);  // 2.5 s out, but only 0.5 m
  REQUIRE(failsOnly(long_out.score(), "corridor"));
  Trace brief;
  brief.outside(8.0, 9.5, 0.5);  // 1.5 s, 0.5 m: within both limits
  REQUIRE(brief.score().passed);
}

TEST_CASE("lesson fails: clearance under the threshold, or a contact", "[unit]") {
  Trace t;
  t.frames[1200].clearance_m = 0.8;
  const auto r = t.score();
  REQUIRE(failsOnly(r, "clearance"));
  REQUIRE(r.reasons.front().find("min 0.80 m (limit 1.00 m) at t = 6.00 s") != std::string::npos);
  Trace hit;
  hit.events.push_back({6000, 6.0, events::kCollision, "obstacle 3"});
  const auto h = hit.score();
  REQUIRE(failsOnly(h, "clearance"));
  REQUIRE(h.score == Approx(130.0 - 20.0 - 50.0));  // the criterion's points, and the collision penalty
}

TEST_CASE("lesson fails: a loss of separation", "[unit]") {
  Trace t;
  t.events.push_back({7000, 7.0, events::kLosStart, "PAV 60001: 9.20 m apart"});
  t.events.push_back({8000, 8.0, events::kLosEnd, "PAV 60001"});
  const auto r = t.score();
  REQUIRE(failsOnly(r, "separation"));
  REQUIRE(r.reasons.front().find("PAV 60001: 9.20 m apart at t = 7.00 s") != std::string::npos);
  REQUIRE(r.score == Approx(130.0 - 20.0 - 20.0));
  // Without traffic in the scenario there is no separation criterion.
  REQUIRE(Trace().score(kLesson, quiet()).criteria.size() == 5);
}

TEST_CASE("lesson fails: over the time limit", "[unit]") {
  Trace t;
  t.lastGateAt(21.0);  // the last gate after the 20 s limit
  const auto r = t.score();
  REQUIRE(failsOnly(r, "time_limit"));
  REQUIRE(r.reasons.front() == "time limit: last gate at 21.00 s, limit 20 s");
}

TEST_CASE("lesson fails: the assist used when it must be off", "[unit]") {
  // Flown with the assist on.
  Scenario on = scenario();
  on.assist = true;
  const auto r = Trace().score(kLesson, on);
  REQUIRE(failsOnly(r, "assist"));
  REQUIRE(r.reasons.front().find("flown with the assist on") != std::string::npos);
  // Switched on in flight (the live view's toggle records it), and correcting the command.
  Trace t;
  t.events.push_back({9000, 9.0, "assist_on", "pilot toggled the assist"});
  t.frames[1900].avoidance.pitch_rad = 0.05;
  const auto s = t.score();
  REQUIRE(failsOnly(s, "assist"));
  REQUIRE(criterion(s, "assist").detail.find("assist switched on at t = 9.00 s") != std::string::npos);
  REQUIRE(criterion(s, "assist").detail.find("corrected the command at t = 9.50 s") != std::string::npos);
}

TEST_CASE("a lesson without gates is held for its time limit", "[unit]") {
  const std::string hold =
      R"({"format": "pavtrainer-lesson", "name": "hold", "task": "Hold.", "scenario": "x",
    "time_limit": 15})";
  Scenario none;
  Trace t;
  t.events.clear();
  REQUIRE(t.score(hold, none).passed);
  t.frames.resize(2000);  // ended at 9.995 s
  const auto r = t.score(hold, none, "aborted");
  REQUIRE(failsOnly(r, "time_limit"));
  REQUIRE(r.reasons.front().find("before the 15 s to hold (aborted)") != std::string::npos);
}

TEST_CASE("the live state follows the flight", "[unit]") {
  Trace t;
  LessonEvaluator e(lessonFromJson(kLesson, "lesson.json"), scenario());
  for (std::size_t i = 0; i < 1500; ++i) e.frame(t.frames[i]);  // to 7.5 s
  e.event(t.events[0]);
  auto l = e.live();
  REQUIRE(l.task == "Fly the three gates.");
  REQUIRE(l.elapsed_s == Approx(7.495));
  REQUIRE(l.time_limit_s == 20.0);
  REQUIRE(l.gates_passed == 1);
  REQUIRE(l.gates_total == 3);
  REQUIRE(l.verdict == "flying");
  e.event({8000, 8.0, events::kLosStart, "PAV 7: 3.00 m apart"});
  REQUIRE(e.live().verdict == "failing: loss of separation with PAV 7: 3.00 m apart at t = 8.00 s");
}

TEST_CASE("a lesson chooses the flight mode a keyboard or pad starts in", "[unit]") {
  CHECK(lessonFromJson(kLesson, "l.json").flight_mode.empty());  // the pilot's default
  std::string text = kLesson;
  text.replace(text.find("\"assist\""), 0, "\"flight_mode\": \"position\", ");
  CHECK(lessonFromJson(text, "l.json").flight_mode == "position");
}

TEST_CASE("a bad lesson file names the file, the field and the value", "[unit]") {
  const auto bad = [](const std::string& edit_from, const std::string& edit_to) {
    std::string text = kLesson;
    const auto at = text.find(edit_from);
    REQUIRE(at != std::string::npos);
    text.replace(at, edit_from.size(), edit_to);
    try {
      lessonFromJson(text, "my-lesson.json");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(bad("\"time_limit\": 20", "\"time_limit\": -3") ==
        "my-lesson.json: time_limit = -3: must be a finite number > 0");
  CHECK(bad("\"time_limit\": 20,", "") == "my-lesson.json: time_limit = (missing): is required");
  CHECK(bad("\"assist\": \"off\"", "\"assist\": \"maybe\"") ==
        "my-lesson.json: assist = \"maybe\": must be \"any\", \"on\" or \"off\"");
  CHECK(bad("\"max_deviation\": 1.0", "\"max_deviation\": \"far\"") ==
        "my-lesson.json: criteria.corridor.max_deviation = \"far\": must be a finite number >= 0");
  CHECK(bad("\"min_clearance\": 1.0", "\"min_clearence\": 1.0") ==
        "my-lesson.json: criteria.min_clearence = 1.0: unknown key");
  CHECK(bad("\"pavtrainer-lesson\"", "\"pavtrainer-session\"") ==
        "my-lesson.json: format = \"pavtrainer-session\": must be \"pavtrainer-lesson\"");
  CHECK(bad("\"three-gates\"", "\"Three Gates\"") ==
        "my-lesson.json: name = \"Three Gates\": must be 1-64 characters of a-z, 0-9 and '-', not starting "
        "with '-'");
  CHECK(bad("\"assist\": \"off\"", "\"assist\": \"off\", \"flight_mode\": \"sport\"") ==
        "my-lesson.json: flight_mode = \"sport\": must be \"manual\", \"altitude\" or \"position\"");
  CHECK(bad("\"assist\": \"off\"", "\"assist\": \"off\", \"flight_mode\": 2") ==
        "my-lesson.json: flight_mode = 2: must be a string");
  CHECK(bad("\"time_limit\": 20", "\"time_limit\": 20, \"duration\": 10") ==
        "my-lesson.json: duration = 10: must be >= time_limit = 20 (the flight must last the limit)");
}

TEST_CASE("progress over a folder: attempts per participant and lesson in time order", "[unit]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pav_lesson_progress_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Trace clean, late;
  late.lastGateAt(21.0);
  struct Flight {
    const char* file;
    const char* participant;
    const char* utc;
    const Trace* trace;
  };
  // Files in another order than their times: progress orders by time.
  for (const Flight& f : {Flight{"a.json", "p1", "2026-12-17T09:00:00Z", &clean},
                          Flight{"b.json", "p1", "2026-12-17T08:00:00Z", &late},
                          Flight{"c.json", "p2", "2026-12-17T08:30:00Z", &late}}) {
    Session s;
    s.participant = f.participant;
    s.created_utc = f.utc;
    s.scenario = quiet();
    s.lesson_path = "lesson.json";
    s.lesson_json = lessonFromJson(kLesson, "lesson.json").json;
    s.frames = f.trace->frames;
    s.events = f.trace->events;
    writeSession(s, (dir / f.file).string());
  }
  Session plain;  // no lesson: not counted
  plain.scenario = quiet();
  writeSession(plain, (dir / "d.json").string());
  std::ofstream(dir / "e.json") << "{ not a session";
  const auto r = collectProgress(dir.string());
  REQUIRE(r.without_lesson == 1);
  REQUIRE(r.skipped.size() == 1);
  REQUIRE(r.skipped[0].find("e.json") != std::string::npos);
  REQUIRE(r.lessons.size() == 2);
  const auto& p1 = r.lessons[0];
  REQUIRE(p1.participant == "p1");
  REQUIRE(p1.lesson == "three-gates");
  REQUIRE(p1.attempts == 2);
  REQUIRE(p1.passes == 1);
  REQUIRE(p1.first_pass == 2);              // b (08:00, late) then a (09:00, clean)
  REQUIRE(p1.best_score == Approx(110.0));  // no traffic: no separation criterion
  REQUIRE(p1.latest.file.find("a.json") != std::string::npos);
  REQUIRE(p1.latest.result.passed);
  const auto& p2 = r.lessons[1];
  REQUIRE(p2.participant == "p2");
  REQUIRE(p2.attempts == 1);
  REQUIRE(p2.first_pass == 0);
  REQUIRE(p2.best_score == Approx(90.0));
  REQUIRE(p2.latest.result.reasons.front() == "time limit: last gate at 21.00 s, limit 20 s");
  REQUIRE(r.attempts.size() == 3);
  REQUIRE(r.attempts[0].file.find("b.json") != std::string::npos);
  const std::string csv = progressCsv(r);
  REQUIRE(csv.find("p1,three-gates,2,2,1,yes,2,110,110,") != std::string::npos);
  REQUIRE(progressJson(r).find("\"first_pass_attempt\": 2") != std::string::npos);
  // The session read back evaluates its lesson into the summary, as the live run does.
  const auto back = readSession((dir / "b.json").string());
  REQUIRE(back.summary.lesson);
  REQUIRE_FALSE(back.summary.lesson->passed);
  fs::remove_all(dir);
}

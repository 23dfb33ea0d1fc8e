// The one session-analysis pass against each part computed on its own over the fully loaded session: the
// summary and metrics (summarize), the airspace metrics (computeAirspaceMetrics), the cue statistics
// (cueStatistics of every frame's recorded cue), a lesson's result (evaluateLesson) and the factors; and a
// reader that asks for a part only gets that part, with the same numbers.
#include "recordings/analysis/session_analysis.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/recorded_cue.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/extra_fields.hpp"
#include "recordings/session/session_io.hpp"

namespace fs = std::filesystem;
using namespace pav;
using recordings::Frame;
using recordings::Session;

namespace {

std::string asset(const std::string& rel) {
  return std::string(PAV_SOURCE_DIR) + "/assets/" + rel;
}

std::string summaryText(const recordings::Summary& summary) {
  Session s;
  s.summary = summary;
  const std::string all = recordings::sessionJson(s);
  return all.substr(all.find("\"summary\""));
}

std::string metricsText(const recordings::Metrics& m) {
  recordings::Summary s;
  s.metrics = m;
  return summaryText(s);
}

// A lesson flown east through the first gates with a force cue, a traffic separation and a collision: every
// part of the analysis has something to measure.
Session lessonSession() {
  Session s;
  s.scenario = recordings::loadScenario(asset("scenarios/lesson-first-gates.json"));
  s.scenario.haptics.law = haptics::Law::kForce;
  s.haptics = "force";
  s.participant = "p1";
  s.condition = "cued";
  const auto lesson = recordings::loadLesson(asset("lessons/first-gates.json"));
  s.lesson_path = lesson.file;
  s.lesson_json = lesson.json;
  const int per = s.scenario.physics_hz / s.scenario.control_hz;
  namespace hf = recordings::haptic_fields;
  namespace af = recordings::airspace_fields;
  for (int i = 0; i < 2400; ++i) {
    Frame f;
    f.tick = static_cast<std::int64_t>(i) * per;
    f.t_s = static_cast<double>(f.tick) / s.scenario.physics_hz;
    const double t = f.t_s;
    f.p_WB = {2.0 * t, 0.5 * std::sin(0.7 * t), 3.0 + 0.2 * std::sin(t)};
    f.v_WB_W = {2.0, 0.35 * std::cos(0.7 * t), 0.2 * std::cos(t)};
    f.pilot_raw = {0.2 * std::sin(3 * t), 0.6, 0, 0.5};
    f.pilot.pitch_rad = 0.1;
    f.avoidance.roll_rad = 0.01 * std::sin(5 * t);
    f.clearance_m = 3.0 + std::cos(0.5 * t);
    f.n_in_soi = i % 5 ? 3 : 0;
    const double cue = 0.4 * std::sin(2 * t);
    f.extra = {{hf::kLaw, 1.0},
               {hf::kCueRoll, cue},
               {hf::kCuePitch, -cue},
               {hf::kCueThrottle, 0.0},
               {hf::kIntensity, std::abs(cue)},
               {hf::kSaturated, std::abs(cue) > 0.35 ? 1.0 : 0.0},
               {af::kAirwayDeviation, i > 100 && i < 300 ? 0.4 : 0.0},
               {af::kTrafficSeparation, 20.0 - 0.005 * i}};
    s.frames.push_back(f);
  }
  s.events.push_back({2000, 2.0, recordings::events::kGate, "gate 1"});
  s.events.push_back({6000, 6.0, recordings::events::kGate, "gate 2"});
  s.events.push_back({9000, 9.0, recordings::events::kCollision, "obstacle 3"});
  s.summary = recordings::summarize(s.scenario, s.frames, s.events, "completed");
  return s;
}

fs::path written(const Session& s, const std::string& name) {
  const auto d = fs::temp_directory_path() / ("pav_session_analysis." + std::to_string(::getpid()));
  fs::create_directories(d);
  const auto p = d / name;
  recordings::writeSession(s, p.string());
  return p;
}

}  // namespace

TEST_CASE("one analysis pass gives what each part gives over the loaded session", "[functional]") {
  const auto path = written(lessonSession(), "lesson.json").string();
  const auto r = recordings::analyzeSessionFile(path);
  const auto loaded = recordings::readSession(path);  // every frame held
  REQUIRE(loaded.frames.size() == 2400);

  CHECK(summaryText(r.summary) ==
        summaryText(recordings::summarize(loaded.scenario, loaded.frames, loaded.events, "completed")));
  CHECK(metricsText(r.a.metrics) ==
        metricsText(recordings::computeMetrics(loaded.scenario, loaded.frames, loaded.events)));
  CHECK(r.a.metrics.collisions == 1);

  const auto airspace = recordings::computeAirspaceMetrics(loaded.scenario, loaded.frames, loaded.events);
  REQUIRE(airspace.has_airspace);
  REQUIRE(r.a.airspace);
  for (const auto& d : recordings::airspaceMetricDefs()) {
    INFO(d.name);
    CHECK(d.get(*r.a.airspace) == d.get(airspace));
  }

  std::vector<haptics::CueSample> samples;
  for (const auto& f : loaded.frames) {
    const auto c = recordings::recordedCue(f);
    REQUIRE(c);
    samples.push_back({c->axes, c->intensity, c->saturated});
  }
  const auto cues = haptics::cueStatistics(samples, 1.0 / loaded.scenario.control_hz);
  REQUIRE(r.a.cues);
  for (const auto& d : recordings::cueMetricDefs()) {
    INFO(d.name);
    CHECK(d.get(*r.a.cues) == d.get(cues));
  }
  CHECK(r.a.cues->time_saturated_s > 0.0);

  const auto lesson = recordings::evaluateLesson(loaded);
  REQUIRE(lesson);
  REQUIRE(r.lesson);
  REQUIRE(r.lesson_spec);
  CHECK(r.lesson_spec->name == "first-gates");
  CHECK(r.lesson->score == lesson->score);
  CHECK(r.lesson->reasons == lesson->reasons);
  CHECK(r.lesson->gates_passed == 2);

  recordings::AnalyzedSession factors;
  recordings::setFactors(factors, loaded);
  CHECK(r.a.participant == "p1");
  CHECK(r.a.task == factors.task);
  CHECK(r.a.haptics == "force");
  CHECK(r.a.status == "completed");
  CHECK(r.header.frames.empty());
}

TEST_CASE("an analysis that asks for the lesson only computes nothing else, with the same result",
          "[functional]") {
  const auto path = written(lessonSession(), "lesson-only.json").string();
  recordings::SessionAnalysisOptions only;
  only.summary = only.airspace = only.cues = false;
  const auto part = recordings::analyzeSessionFile(path, only);
  const auto all = recordings::analyzeSessionFile(path);
  REQUIRE(part.lesson);
  CHECK(part.lesson->score == all.lesson->score);
  CHECK(part.lesson->criteria.size() == all.lesson->criteria.size());
  CHECK_FALSE(part.a.airspace);
  CHECK_FALSE(part.a.cues);
  CHECK(part.a.metrics.collisions == 0);  // not computed
  CHECK(part.a.status == "completed");
}

TEST_CASE("a session without a cue law, airspace or lesson has none of them", "[functional]") {
  const auto path = std::string(PAV_SOURCE_DIR) + "/tests/fixtures/sessions/headon-points-3.5s.json";
  const auto r = recordings::analyzeSessionFile(path);
  const auto loaded = recordings::readSession(path);
  CHECK_FALSE(r.a.airspace);
  CHECK_FALSE(r.a.cues);
  CHECK_FALSE(r.lesson);
  CHECK(summaryText(r.summary) == summaryText(loaded.summary));
}

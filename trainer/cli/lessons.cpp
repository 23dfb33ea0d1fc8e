// pavtrainer lessons, progress; what fly --lesson needs (the lesson's scenario and pilot) and the debrief
// printed after every fly session (docs/lessons.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/progress.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/compressed_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/view/hud.hpp"

namespace pav::cli {
namespace {

namespace fs = std::filesystem;

// A lesson's reference to a file: a bare name is a built-in (fly resolves it), a path is relative to the
// lesson's folder.
std::string nearLesson(const recordings::LessonSpec& spec, const std::string& ref) {
  if (ref.find('/') == std::string::npos || fs::path(ref).is_absolute()) return ref;
  return (fs::path(spec.file).parent_path() / ref).lexically_normal().string();
}

// The criteria that apply: gates and separation only where the scenario has them.
std::string criteriaText(const recordings::LessonSpec& s, const recordings::Scenario& sc) {
  std::string out;
  if (s.gates && !sc.airspace.gates.empty())
    out = std::to_string(sc.airspace.gates.size()) + (s.gates_in_order ? " gates in order" : " gates");
  const auto add = [&](const std::string& t) { out += (out.empty() ? "" : ", ") + t; };
  char buf[120];
  if (s.corridor_max_deviation_m) {
    std::snprintf(buf, sizeof buf, "corridor (%.1f m, %.0f s out)", *s.corridor_max_deviation_m,
                  s.corridor_max_time_outside_s.value_or(0.0));
    add(buf);
  }
  if (s.min_clearance_m) {
    std::snprintf(buf, sizeof buf, "clearance >= %.1f m", *s.min_clearance_m);
    add(buf);
  }
  if (s.separation && !sc.traffic.empty()) add("separation");
  if (s.assist != recordings::LessonAssist::kAny)
    add(s.assist == recordings::LessonAssist::kOff ? "assist off" : "assist on");
  return out;
}

int listLessons() {
  const auto& data = trainer::dataDir();
  std::vector<recordings::LessonSpec> specs;
  for (const auto& name : trainer::builtinNames(data, "lessons"))
    specs.push_back(recordings::loadLesson(trainer::resolveDataFile("--lesson", name, "lessons", data)));
  std::stable_sort(specs.begin(), specs.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  std::printf("%-3s %-28s %-20s %6s  %-52s %s\n", "#", "lesson", "scenario", "limit", "criteria",
              "what it trains");
  for (const auto& s : specs) {
    const auto sc = recordings::loadScenario(
        trainer::resolveDataFile("scenario", nearLesson(s, s.scenario), "scenarios"));
    std::printf("%-3d %-28s %-20s %4.0f s  %-52s %s\n", s.order, s.name.c_str(), s.scenario.c_str(),
                s.time_limit_s, criteriaText(s, sc).c_str(), s.trains.c_str());
  }
  return 0;
}

struct ProgressOptions {
  std::string dir, json, csv;
};

int progress(const ProgressOptions& o) {
  // The inputs: every *.json and *.json.zst of DIR (what collectProgress reads), so no output replaces a
  // trainee's session.
  std::vector<std::pair<std::string, std::string>> inputs;
  std::error_code ec;
  for (fs::directory_iterator it(o.dir, ec), end; !ec && it != end; it.increment(ec))
    if (recordings::sessionFileName(it->path().filename().string()) && it->is_regular_file(ec))
      inputs.emplace_back("DIR", it->path().string());
  checkFiles(inputs, {{"--json", o.json, recordings::OutputKind::kDerived},
                      {"--csv", o.csv, recordings::OutputKind::kDerived}});
  const auto report = recordings::collectProgress(o.dir);
  for (const auto& s : report.skipped) std::fprintf(stderr, "pavtrainer: skipped %s\n", s.c_str());
  std::string participant = "\x01";
  for (const auto& p : report.lessons) {
    if (p.participant != participant) {
      participant = p.participant;
      std::printf("%sparticipant %s\n", &p == &report.lessons.front() ? "" : "\n",
                  participant.empty() ? "(none)" : participant.c_str());
      std::printf("  %-3s %-28s %-8s %8s  %-6s %-13s %s\n", "#", "lesson", "pilot", "attempts", "passed",
                  "best", "latest");
    }
    // Scores as recorded (139.5/140, not 139/140).
    const std::string best = trainer::pointsText(p.best_score) + "/" + trainer::pointsText(p.max_score);
    const std::string latest = std::string(p.latest.result.passed ? "PASS " : "FAIL ") +
                               trainer::pointsText(p.latest.result.score) + " (" + p.latest.created_utc + ")";
    const std::string passed = p.first_pass ? "yes #" + std::to_string(p.first_pass) : "no";
    std::printf("  %-3d %-28s %-8s %8d  %-6s %-13s %s\n", p.order, p.lesson.c_str(), p.pilot.c_str(),
                p.attempts, passed.c_str(), best.c_str(), latest.c_str());
    if (!p.latest.result.passed) {
      for (const auto& why : p.latest.result.reasons)
        std::printf("      %-28s latest fail: %s\n", "", why.c_str());
    }
  }
  if (std::any_of(report.lessons.begin(), report.lessons.end(),
                  [](const auto& p) { return p.pilot != "trainee"; }))
    std::printf(
        "(pilot: trainee = flown at a keyboard or pad; others are scripted demos, not the trainee's "
        "passes)\n");
  if (report.lessons.empty()) std::printf("no lesson sessions in %s\n", o.dir.c_str());
  if (report.without_lesson > 0)
    std::printf("(%d session(s) without a lesson not counted)\n", report.without_lesson);
  if (!o.json.empty()) recordings::writeFileAtomically(o.json, recordings::progressJson(report));
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, recordings::progressCsv(report));
  return 0;
}

}  // namespace

LessonPlan planLesson(const std::string& arg) {
  LessonPlan p;
  p.spec = recordings::loadLesson(trainer::resolveDataFile("--lesson", arg, "lessons"));
  p.scenario = nearLesson(p.spec, p.spec.scenario);
  // Resolved here, so a scenario the lesson names that is not found is the lesson file's error (its
  // "scenario" key), not a --scenario the user never gave.
  try {
    p.scenario = trainer::resolveDataFile("scenario", p.scenario, "scenarios");
  } catch (const recordings::ConfigError& e) {
    throw recordings::ConfigError(p.spec.file, "scenario", p.spec.scenario,
                                  std::string("names no scenario that is found (") + e.what() + ")");
  }
  std::error_code ec;
  if (!fs::exists(p.scenario, ec))
    throw recordings::ConfigError(p.spec.file, "scenario", p.spec.scenario,
                                  "names no scenario that is found (no such file: " + p.scenario + ")");
  if (p.spec.pilot.rfind("script:", 0) == 0)
    p.pilot = "script:" + nearLesson(p.spec, p.spec.pilot.substr(7));
  else
    p.pilot = p.spec.pilot.empty() ? "cruise" : p.spec.pilot;
  return p;
}

void printDebrief(const recordings::Session& s) {
  const auto& d = s.summary.debrief;
  std::printf("debrief      max speed %.2f m/s, max altitude %.2f m, distance %.1f m, flight time %.1f s\n",
              d.max_speed_mps, d.max_altitude_m, d.distance_m, d.flight_time_s);
  std::printf("             in the assist's field %.1f s, assist authority %.1f %%, closest approach %s",
              d.time_in_field_s, 100.0 * d.assist_authority_share, fmt(d.closest_approach_m, "m").c_str());
  if (d.closest_traffic_m) std::printf(", nearest traffic %.1f m", *d.closest_traffic_m);
  std::printf("\n");
  if (!s.summary.lesson) return;
  const auto& r = *s.summary.lesson;
  std::printf("lesson       %s: %s, score %s of %s\n", r.name.c_str(), r.passed ? "PASSED" : "FAILED",
              trainer::pointsText(r.score).c_str(), trainer::pointsText(r.max_score).c_str());
  for (const auto& c : r.criteria)
    std::printf("  %-11s %-4s %4s/%-3s %s\n", c.name.c_str(), c.passed ? "ok" : "FAIL",
                trainer::pointsText(c.points).c_str(), trainer::pointsText(c.max_points).c_str(),
                c.detail.c_str());
  for (const auto& [what, points] : r.penalties)
    std::printf("  %-11s -%.1f %s\n", "penalty", points, what.c_str());
  for (const auto& why : r.reasons) std::printf("  %-11s %s\n", "fail", why.c_str());
}

Command addLessonsCommand(CLI::App& app) {
  auto* c =
      app.add_subcommand("lessons", "the course: each lesson's name, criteria, time limit, what it trains");
  return {c, [] { return listLessons(); }};
}

Command addProgressCommand(CLI::App& app) {
  auto o = std::make_shared<ProgressOptions>();
  auto* c =
      app.add_subcommand("progress", "a trainee's progress through the lessons from the sessions in DIR");
  c->add_option("DIR", o->dir, "folder of recorded sessions")->required();
  c->add_option("--json", o->json, "the progress as JSON");
  c->add_option("--csv", o->csv, "one row per participant and lesson");
  return {c, [o] { return progress(*o); }};
}

}  // namespace pav::cli

#include "recordings/analysis/progress.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/session_analysis.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/compressed_file.hpp"
#include "recordings/session/csv.hpp"
#include "recordings/session/session_io.hpp"

namespace pav::recordings {
namespace {

namespace fs = std::filesystem;

// The session's lesson attempt, from its one analysis pass (the lesson evaluated frame by frame, no frame
// kept).
LessonAttempt attemptOf(const fs::path& f, const AnalyzedFile& r) {
  LessonAttempt a;
  a.file = f.string();
  a.participant = r.header.participant;
  a.created_utc = r.header.created_utc;
  const std::string& pilot = r.header.pilot;
  a.pilot = pilot == "keyboard" || pilot == "joystick" ? "trainee" : pilot;
  std::error_code mtime;
  a.written_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(fs::last_write_time(f, mtime).time_since_epoch())
          .count();
  a.lesson = r.lesson_spec->name;
  a.order = r.lesson_spec->order;
  a.status = r.a.status;
  a.result = *r.lesson;
  return a;
}

}  // namespace

ProgressReport progressOf(std::vector<LessonAttempt> attempts) {
  ProgressReport r;
  std::stable_sort(attempts.begin(), attempts.end(), [](const LessonAttempt& a, const LessonAttempt& b) {
    // created_utc has whole seconds (and SOURCE_DATE_EPOCH may fix it): within one, the file written first
    // is the earlier attempt; the name only when both agree to the nanosecond.
    return std::tie(a.participant, a.created_utc, a.written_ns, a.file) <
           std::tie(b.participant, b.created_utc, b.written_ns, b.file);
  });
  std::map<std::tuple<std::string, std::string, std::string>, LessonProgress> by;
  for (const auto& a : attempts) {
    auto& p = by[{a.participant, a.pilot, a.lesson}];
    p.participant = a.participant;
    p.pilot = a.pilot;
    p.lesson = a.lesson;
    p.order = a.order;
    ++p.attempts;
    if (a.result.passed) {
      ++p.passes;
      if (p.first_pass == 0) p.first_pass = p.attempts;
    }
    if (p.attempts == 1 || a.result.score > p.best_score) p.best_score = a.result.score;
    p.max_score = a.result.max_score;
    p.latest = a;
  }
  for (auto& [key, p] : by) r.lessons.push_back(p);
  std::stable_sort(r.lessons.begin(), r.lessons.end(), [](const LessonProgress& a, const LessonProgress& b) {
    // The trainee's own rows first, then each scripted pilot's.
    const bool at = a.pilot == "trainee", bt = b.pilot == "trainee";
    return std::make_tuple(a.participant, !at, a.pilot, a.order, a.lesson) <
           std::make_tuple(b.participant, !bt, b.pilot, b.order, b.lesson);
  });
  r.attempts = std::move(attempts);
  return r;
}

ProgressReport collectProgress(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError(dir, "", "", "is not a folder of sessions");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (sessionFileName(it->path().filename().string()) && it->is_regular_file(ec))
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  std::vector<LessonAttempt> attempts;
  std::vector<std::string> skipped;
  int without = 0;
  SessionAnalysisOptions lesson_only;
  lesson_only.summary = lesson_only.airspace = lesson_only.cues = false;
  for (const auto& f : files) {
    AnalyzedFile r;
    try {
      r = analyzeSessionFile(f.string(), lesson_only);
    } catch (const ConfigError& e) {
      skipped.push_back(e.what());
      continue;
    }
    if (!r.lesson) {
      ++without;
      continue;
    }
    attempts.push_back(attemptOf(f, r));
  }
  auto r = progressOf(std::move(attempts));
  r.skipped = std::move(skipped);
  r.without_lesson = without;
  return r;
}

std::string progressJson(const ProgressReport& r) {
  using nlohmann::json;
  json lessons = json::array(), attempts = json::array();
  for (const auto& p : r.lessons)
    lessons.push_back({{"participant", p.participant},
                       {"pilot", p.pilot},
                       {"lesson", p.lesson},
                       {"order", p.order},
                       {"attempts", p.attempts},
                       {"passes", p.passes},
                       {"passed", p.passes > 0},
                       {"first_pass_attempt", p.first_pass ? json(p.first_pass) : json(nullptr)},
                       {"best_score", p.best_score},
                       {"max_score", p.max_score},
                       {"latest",
                        {{"file", p.latest.file},
                         {"created_utc", p.latest.created_utc},
                         {"passed", p.latest.result.passed},
                         {"score", p.latest.result.score},
                         {"reasons", p.latest.result.reasons}}}});
  for (const auto& a : r.attempts)
    attempts.push_back({{"file", a.file},
                        {"participant", a.participant},
                        {"pilot", a.pilot},
                        {"created_utc", a.created_utc},
                        {"lesson", a.lesson},
                        {"status", a.status},
                        {"passed", a.result.passed},
                        {"score", a.result.score},
                        {"max_score", a.result.max_score},
                        {"reasons", a.result.reasons}});
  return json{{"lessons", lessons},
              {"attempts", attempts},
              {"skipped", r.skipped},
              {"sessions_without_lesson", r.without_lesson}}
             .dump(1) +
         "\n";
}

std::string progressCsv(const ProgressReport& r) {
  std::ostringstream out;
  out << "participant,lesson,order,attempts,passes,passed,first_pass_attempt,best_score,max_score,latest_"
         "file,"
         "latest_utc,latest_passed,latest_score,latest_reasons,pilot\n";
  for (const auto& p : r.lessons) {
    std::string reasons;
    for (const auto& x : p.latest.result.reasons) reasons += (reasons.empty() ? "" : "; ") + x;
    out << csvField(p.participant) << ',' << csvField(p.lesson) << ',' << p.order << ',' << p.attempts << ','
        << p.passes << ',' << (p.passes > 0 ? "yes" : "no") << ','
        << (p.first_pass ? std::to_string(p.first_pass) : "") << ',' << p.best_score << ',' << p.max_score
        << ',' << csvField(p.latest.file) << ',' << p.latest.created_utc << ','
        << (p.latest.result.passed ? "yes" : "no") << ',' << p.latest.result.score << ',' << csvField(reasons)
        << ',' << csvField(p.pilot) << '\n';
  }
  return out.str();
}

}  // namespace pav::recordings

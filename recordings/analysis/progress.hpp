// A trainee's progress through the lessons, from their recorded sessions (pavtrainer progress DIR): each
// session flown with a lesson (its header's lesson) is re-evaluated from its frames and events, the same
// evaluation the live run wrote into its summary; attempts are grouped per participant and lesson in time
// order. docs/lessons.md#progress.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "recordings/session/session.hpp"

namespace pav::recordings {

struct LessonAttempt {
  std::string file, participant, created_utc, lesson;
  // Who flew it: "trainee" for a person at a keyboard or a pad, else the session's pilot ("script", "cruise",
  // "replay"): a scripted demo under a trainee's id is not the trainee's pass.
  std::string pilot = "trainee";
  std::int64_t written_ns = 0;  // the file's modification time: orders attempts within one created_utc second
  int order = 0;                // the lesson's place in its course
  std::string status;
  LessonResult result;
};

/// One participant's record on one lesson.
struct LessonProgress {
  std::string participant, lesson, pilot;  // one row per participant, pilot and lesson
  int order = 0;
  int attempts = 0, passes = 0;
  int first_pass = 0;  // the attempt (1-based) that first passed; 0: none yet
  double best_score = 0.0, max_score = 0.0;
  LessonAttempt latest;
};

struct ProgressReport {
  std::vector<LessonAttempt> attempts;  // by participant, then time
  std::vector<LessonProgress> lessons;  // by participant, then the course order
  std::vector<std::string> skipped;     // "FILE: why" for files that are not readable sessions
  int without_lesson = 0;               // sessions flown without a lesson
};

/// Every *.json session in dir (not its subfolders). A file that is not a readable session is listed in
/// skipped, not fatal; dir itself must be a folder (ConfigError otherwise).
ProgressReport collectProgress(const std::string& dir);
/// The same over attempts already read (tests).
ProgressReport progressOf(std::vector<LessonAttempt> attempts);

std::string progressJson(const ProgressReport& report);
/// One row per participant and lesson.
std::string progressCsv(const ProgressReport& report);

}  // namespace pav::recordings

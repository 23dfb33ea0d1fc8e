// Lesson results over a study (docs/studies.md#lessons): per condition and lesson, how many sessions passed
// (the rate with a 95 % Wilson interval) and the points (mean, sd, n), for analyze and the report. The
// results themselves are each session's (recordings::LessonEvaluator, the same as fly's debrief).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pav::study {

struct LessonOutcome {
  std::string path, participant, condition, lesson;
  bool passed = false;
  double score = 0.0, max_score = 0.0;
};

struct LessonStats {
  std::string condition, lesson;
  std::size_t n = 0, passed = 0;
  double pass_rate = 0.0, pass_lo = 0.0, pass_hi = 0.0;  // 95 % Wilson interval
  double score_mean = 0.0;
  std::optional<double> score_sd;  // n >= 2
  double max_score = 0.0;          // the lesson's most points (the largest seen)
};

/// Grouped by condition (in first-seen order), then lesson (first-seen order).
std::vector<LessonStats> lessonStats(std::span<const LessonOutcome> outcomes);
/// The table analyze prints ("lessons" heading); empty without outcomes.
std::string lessonTable(std::span<const LessonStats> stats);
/// Rows of analyze's --long CSV: lesson_passed (0/1) and lesson_score (points) per lesson session, each after
/// its session's leading columns (recordings::analysisLongLead, leads[i] for outcomes[i]).
std::string lessonLongRows(std::span<const LessonOutcome> outcomes, const std::vector<std::string>& leads);
/// A JSON array: per condition and lesson {condition, lesson, n, passed, pass_rate, pass_ci, score_mean,
/// score_sd, max_score}.
std::string lessonStatsJson(std::span<const LessonStats> stats);

}  // namespace pav::study

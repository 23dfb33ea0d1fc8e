#include "trainer/study/lessons.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "recordings/session/csv.hpp"
#include "trainer/safety/suite.hpp"

namespace pav::study {
namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::vector<LessonStats> lessonStats(std::span<const LessonOutcome> outcomes) {
  std::vector<LessonStats> out;
  std::vector<std::vector<double>> scores;
  for (const auto& o : outcomes) {
    std::size_t k = 0;
    while (k < out.size() && !(out[k].condition == o.condition && out[k].lesson == o.lesson)) ++k;
    if (k == out.size()) {
      LessonStats fresh;
      fresh.condition = o.condition;
      fresh.lesson = o.lesson;
      out.push_back(std::move(fresh));
      scores.emplace_back();
    }
    ++out[k].n;
    if (o.passed) ++out[k].passed;
    scores[k].push_back(o.score);
    out[k].max_score = std::max(out[k].max_score, o.max_score);
  }
  // Conditions in first-seen order, each condition's lessons in first-seen order (stable).
  std::vector<std::string> conds;
  for (const auto& s : out)
    if (std::find(conds.begin(), conds.end(), s.condition) == conds.end()) conds.push_back(s.condition);
  std::vector<LessonStats> sorted;
  for (const auto& c : conds) {
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out[k].condition != c) continue;
      auto s = out[k];
      const auto ci = safety::wilson(s.passed, s.n);
      s.pass_rate = static_cast<double>(s.passed) / static_cast<double>(s.n);
      s.pass_lo = ci.lo;
      s.pass_hi = ci.hi;
      double sum = 0;
      for (const double v : scores[k]) sum += v;
      s.score_mean = sum / static_cast<double>(scores[k].size());
      if (scores[k].size() >= 2) {
        double ss = 0;
        for (const double v : scores[k]) ss += (v - s.score_mean) * (v - s.score_mean);
        s.score_sd = std::sqrt(ss / static_cast<double>(scores[k].size() - 1));
      }
      sorted.push_back(std::move(s));
    }
  }
  return sorted;
}

std::string lessonTable(std::span<const LessonStats> stats) {
  if (stats.empty()) return "";
  std::string out =
      "\nlessons: per condition, the sessions that passed (pass rate, 95 % Wilson interval) and the points\n";
  char b[512];
  std::snprintf(b, sizeof b, "%-20s %-28s %4s %6s %9s %17s %8s %8s %6s\n", "condition", "lesson", "n",
                "passed", "pass rate", "95 % CI", "points", "sd", "of");
  out += b;
  for (const auto& s : stats) {
    char ci[48], sd[24];
    std::snprintf(ci, sizeof ci, "[%.3f, %.3f]", s.pass_lo, s.pass_hi);
    if (s.score_sd)
      std::snprintf(sd, sizeof sd, "%.2f", *s.score_sd);
    else
      std::snprintf(sd, sizeof sd, "-");
    std::snprintf(b, sizeof b, "%-20s %-28s %4zu %6zu %9.3f %17s %8.2f %8s %6.0f\n", s.condition.c_str(),
                  s.lesson.c_str(), s.n, s.passed, s.pass_rate, ci, s.score_mean, sd, s.max_score);
    out += b;
  }
  return out;
}

std::string lessonLongRows(std::span<const LessonOutcome> outcomes, const std::vector<std::string>& leads) {
  std::string out;
  for (std::size_t i = 0; i < outcomes.size() && i < leads.size(); ++i) {
    const auto& o = outcomes[i];
    const std::string& lead = leads[i];
    out += lead + ",lesson_passed," + (o.passed ? "1" : "0") + ",1\n";
    out += lead + ",lesson_score," + number(o.score) + ",points\n";
  }
  return out;
}

std::string lessonStatsJson(std::span<const LessonStats> stats) {
  // Names are experiment names ([A-Za-z0-9_.+-]) or paths: escape what JSON needs.
  const auto str = [](const std::string& t) {
    std::string q = "\"";
    for (const char c : t) {
      if (c == '"' || c == '\\') q.push_back('\\');
      if (static_cast<unsigned char>(c) < 0x20) {
        char u[8];
        std::snprintf(u, sizeof u, "\\u%04x", c);
        q += u;
        continue;
      }
      q.push_back(c);
    }
    return q + "\"";
  };
  std::string a = "[";
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const auto& s = stats[i];
    a += (i ? "," : "") + std::string("{\"condition\":") + str(s.condition) + ",\"lesson\":" + str(s.lesson) +
         ",\"n\":" + std::to_string(s.n) + ",\"passed\":" + std::to_string(s.passed) +
         ",\"pass_rate\":" + number(s.pass_rate) + ",\"pass_ci\":[" + number(s.pass_lo) + "," +
         number(s.pass_hi) + "],\"score_mean\":" + number(s.score_mean) +
         ",\"score_sd\":" + (s.score_sd ? number(*s.score_sd) : std::string("null")) +
         ",\"max_score\":" + number(s.max_score) + "}";
  }
  return a + "]";
}

}  // namespace pav::study

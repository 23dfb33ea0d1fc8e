#include "trainer/report/folder_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include "recordings/analysis/analysis.hpp"
#include "recordings/json/json_flat.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/compressed_file.hpp"
#include "trainer/report/html.hpp"
#include "trainer/report/safety_section.hpp"
#include "trainer/report/svg.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/index.hpp"
#include "trainer/study/lessons.hpp"
#include "trainer/study/study.hpp"

namespace pav::report {
namespace {

namespace fs = std::filesystem;
using recordings::ConfigError;

// Whether a file's head declares this format: the key "format" with the name as its value (a file that only
// mentions the name elsewhere, a note quoting it, is another file).
bool declaresFormat(const std::string& head, const char* name) {
  const std::regex key(std::string("\"format\"\\s*:\\s*\"") + name + "\"");
  return std::regex_search(head, key);
}

// The first 64 KB of a file's text (a compressed session's decompressed); empty when unreadable.
std::string peek(const fs::path& p) {
  try {
    return recordings::sessionTextHead(p.string(), 64 * 1024);
  } catch (const ConfigError&) {
    return {};  // a corrupt zstd stream: listed as an ignored file
  }
}

// The 95 % interval of a mean: mean +- t(0.975, n - 1) sd / sqrt(n).
ErrorPoint meanPoint(const std::string& condition, std::optional<double> mean, std::optional<double> sd,
                     std::size_t n) {
  ErrorPoint p{condition, mean.value_or(std::nan("")), 0, 0, "n = " + std::to_string(n)};
  p.lo = p.hi = p.value;
  if (sd && n >= 2 && std::isfinite(*sd)) {
    const double h = recordings::studentT975(n - 1) * *sd / std::sqrt(static_cast<double>(n));
    p.lo = p.value - h, p.hi = p.value + h;
  }
  return p;
}

struct FolderSession {
  recordings::AnalyzedSession a;
  std::string scenario, outcome;
  std::optional<recordings::LessonResult> lesson;
};

// What the folder holds.
struct FolderContent {
  std::size_t files = 0;
  std::vector<FolderSession> sessions;
  std::size_t from_index = 0;  // sessions whose columns came from the study index
  std::vector<std::pair<fs::path, std::vector<recordings::FlatLeaf>>> safety;
  std::vector<std::string> ignored;
};

std::optional<double> column(const recordings::AnalyzedSession& a, const std::string& name) {
  return recordings::analysisColumnValue(recordings::analysisColumnIndex(name), a);
}

std::string pValue(const std::optional<double>& v) {
  if (!v) return std::string("&ndash;");
  char b[32];
  std::snprintf(b, sizeof b, *v < 0.001 ? "%.1e" : "%.4f", *v);
  return std::string(b);
}

// One chart per metric with a point per contrast.
std::string pairedCharts(const std::vector<recordings::PairedComparison>& paired,
                         const std::vector<std::string>& metrics) {
  std::string html = "<div class=\"grid\">";
  for (const auto& m : metrics) {
    ErrorBarChart c;
    c.id = "paired-" + m;
    c.title = m + ": B \u2212 A";
    c.x_label = "contrast B \u2212 A";
    ErrorSeries ser{"mean paired difference \u00b1 95 % CI", paletteColour(1), {}};
    for (const auto& r : paired) {
      if (r.metric != m || !r.mean_diff) continue;
      c.y_label = "difference [" + r.unit + "]";
      const std::string label = r.condition_b + " \u2212 " + r.condition_a;
      c.categories.push_back(label);
      ErrorPoint p{label, *r.mean_diff, r.ci_low.value_or(*r.mean_diff), r.ci_high.value_or(*r.mean_diff),
                   "n = " + std::to_string(r.n)};
      ser.points.push_back(p);
    }
    c.series.push_back(std::move(ser));
    html += errorBarChartSvg(c, 492, 270);
  }
  return html + "</div>\n";
}

std::string pairedTableHtml(const std::vector<recordings::PairedComparison>& paired) {
  Table t{{"metric", "unit", "B", "A", "n", "mean B \u2212 A", "95 % CI", "d_z", "p", "p (Holm)"}, {}, ""};
  for (const auto& r : paired) {
    if (r.n < 2 || !r.mean_diff) continue;
    t.rows.push_back({esc(r.metric), esc(r.unit), esc(r.condition_b), esc(r.condition_a), std::to_string(r.n),
                      num(*r.mean_diff),
                      r.ci_low ? "[" + num(*r.ci_low) + ", " + num(*r.ci_high) + "]" : "&ndash;",
                      r.d_z ? num(*r.d_z) : "&ndash;", pValue(r.p), pValue(r.p_holm)});
  }
  return t.rows.empty() ? "" : tableHtml(t);
}

std::string sensitivityHtml(const std::vector<recordings::SensitivityWarning>& warnings) {
  if (warnings.empty()) return "";
  std::string html =
      "<div id=\"sensitivity\" class=\"warning\"><p><b>Sensitivity:</b> these metrics cannot show a "
      "difference between the conditions here (a floor or ceiling effect):</p><ul>";
  for (const auto& w : warnings)
    html += "<li>" + esc(w.metric) + ": " + esc(w.kind) + " (" + esc(w.detail) + ")</li>";
  return html + "</ul></div>\n";
}

// The within-subject comparison (docs/report.md): per metric, each condition against the experiment's first
// (recordings::withinSubject: per participant the mean of each condition, the paired differences' mean with
// its t interval, d_z, Holm-adjusted p), one chart per metric with a point per contrast; then the table, and
// the sensitivity warnings (metrics that cannot differ here).
std::string pairedSection(const std::vector<recordings::AnalyzedSession>& analyzed,
                          const std::vector<std::string>& order) {
  const auto paired = recordings::withinSubject(analyzed, order);
  const auto warnings = recordings::sensitivityCheck(analyzed);
  // A chart per metric that varies (a constant one is named in the warnings below instead).
  std::set<std::string> constant;
  for (const auto& w : warnings)
    if (w.kind == "constant") constant.insert(w.metric);
  std::vector<std::string> metrics;
  for (const auto& r : paired)
    if (r.n >= 2 && r.ci_low && !constant.count(r.metric) &&
        std::find(metrics.begin(), metrics.end(), r.metric) == metrics.end())
      metrics.push_back(r.metric);
  if (metrics.empty() && warnings.empty()) return "";
  std::string html = "<h2 id=\"paired\">Within-subject comparison: paired differences</h2>\n";
  if (!paired.empty()) {
    html +=
        "<p class=\"note\">Each point: the mean over the participants of (their mean in B) &minus; (their "
        "mean in A), A = <b>" +
        esc(paired.front().condition_a) +
        "</b>; the bar: its 95 % t interval (n &minus; 1 df, n participants with both). 0 inside the bar: "
        "no difference shown. d<sub>z</sub> = mean / sd of the differences; p: paired t, two-sided, "
        "Holm-adjusted over the contrasts of each metric.</p>\n";
  }
  return html + pairedCharts(paired, metrics) + pairedTableHtml(paired) + sensitivityHtml(warnings);
}

// Every cell's status counted; the rows of the cells that are not done (the first 200).
struct CellStatuses {
  std::size_t with_result = 0, failed = 0, running = 0, never = 0;
  Table table{{"cell", "status", "participant", "condition", "task", "result file", "error"}, {}, "cells"};
};

CellStatuses cellStatuses(const fs::path& dir, const recordings::StudyFolder& f,
                          const std::map<std::int64_t, study::CellRow>& rows) {
  const bool safety = f.kind == "safety";
  CellStatuses c;
  std::error_code ec;
  for (std::size_t i = 0; i < f.cells; ++i) {
    const std::string rel = study::existingCellPath(
        dir.string(), safety ? study::StudyKind::kSafety : study::StudyKind::kExperiment,
        i);  // either format
    const bool has = fs::is_regular_file(dir / rel, ec);
    const auto it = rows.find(static_cast<std::int64_t>(i));
    std::string status = it == rows.end() ? (has ? "done" : "never started") : it->second.status;
    if (status == "done" && !has) status = "done, result missing";
    c.with_result += has ? 1 : 0;
    if (has && status == "done") continue;
    c.failed += status == "failed";
    c.running += status == "running";
    c.never += status == "never started";
    if (c.table.rows.size() >= 200) continue;
    const study::CellRow empty;
    const auto& r = it == rows.end() ? empty : it->second;
    c.table.rows.push_back({std::to_string(i), "<span class=\"incomplete\">" + esc(status) + "</span>",
                            esc(r.participant), esc(r.condition),
                            esc(r.lesson.empty() ? r.scenario : r.lesson), has ? esc(rel) : "(none)",
                            esc(r.error.substr(0, 200))});
  }
  return c;
}

// A batch's results folder (DIR/study.json): every cell's status, from its result file and the study index
// DIR/study.sqlite (docs/studies.md), so a study with failed, interrupted or never-run cells does not look
// complete. Empty when dir is no results folder.
std::string studyStatusSection(const fs::path& dir) {
  if (!recordings::isStudyFolder(dir.string())) return "";
  const auto f = recordings::readStudyFolder(dir.string());
  std::map<std::int64_t, study::CellRow> rows;
  std::string index_note;
  std::error_code ec;
  const fs::path db = dir / "study.sqlite";
  if (fs::is_regular_file(db, ec)) {
    try {
      for (auto& r : study::StudyIndex::readCells(db.string())) rows[r.cell] = std::move(r);
    } catch (const std::exception& e) {
      index_note =
          std::string("the study index cannot be read (") + e.what() + "): statuses from the files only";
    }
  } else {
    index_note = "no study index (study.sqlite): statuses from the result files only";
  }
  const auto c = cellStatuses(dir, f, rows);
  const std::size_t missing = f.cells - c.with_result;
  std::string html = "<h2 id=\"study\">Study " + esc(f.name) + "</h2>\n<p>" + esc(f.kind) + ", " +
                     std::to_string(f.cells) + " cells, experiment hash " + esc(f.experiment_hash) + ": ";
  if (c.table.rows.empty()) {
    html +=
        "<span class=\"complete\" id=\"study-status\" data-missing=\"0\">complete</span>: every cell has "
        "its result" +
        std::string(index_note.empty() ? " and is done in the index" : "") + ".</p>\n";
  } else {
    html += "<span class=\"incomplete\" id=\"study-status\" data-missing=\"" + std::to_string(missing) +
            "\">INCOMPLETE</span>: " + std::to_string(c.with_result) + " of " + std::to_string(f.cells) +
            " cells have a result; " + std::to_string(c.failed) + " failed, " + std::to_string(c.running) +
            " running or interrupted, " + std::to_string(c.never) +
            " never started. The charts below are over the results there are.</p>\n";
    html += tableHtml(c.table);
    if (c.table.rows.size() >= 200) html += "<p class=\"note\">(the first 200 cells not done)</p>\n";
  }
  if (!index_note.empty()) html += "<p class=\"note\">" + esc(index_note) + "</p>\n";
  return html;
}

std::string lessonTableHtml(const std::vector<study::LessonStats>& stats) {
  Table t{{"condition", "lesson", "n", "passed", "pass rate", "95 % CI", "points (mean)", "sd", "of"},
          {},
          "lessons"};
  for (const auto& st : stats)
    t.rows.push_back({esc(st.condition), esc(st.lesson), std::to_string(st.n), std::to_string(st.passed),
                      num(st.pass_rate), "[" + num(st.pass_lo) + ", " + num(st.pass_hi) + "]",
                      num(st.score_mean), st.score_sd ? num(*st.score_sd) : "", num(st.max_score)});
  return tableHtml(t);
}

// Lesson sessions (fly --lesson, or an experiment's lessons): per condition, each lesson's pass rate (95 %
// Wilson interval) and points (mean, 95 % t interval), one series per lesson, and the table.
std::string lessonSection(const std::vector<FolderSession>& sessions) {
  std::vector<study::LessonOutcome> outcomes;
  for (const auto& s : sessions)
    if (s.lesson)
      outcomes.push_back({s.a.path, s.a.participant, s.a.condition, s.lesson->name, s.lesson->passed,
                          s.lesson->score, s.lesson->max_score});
  if (outcomes.empty()) return "";
  const auto stats = study::lessonStats(outcomes);
  std::vector<std::string> conditions, lessons;
  for (const auto& st : stats) {
    if (std::find(conditions.begin(), conditions.end(), st.condition) == conditions.end())
      conditions.push_back(st.condition);
    if (std::find(lessons.begin(), lessons.end(), st.lesson) == lessons.end()) lessons.push_back(st.lesson);
  }
  ErrorBarChart rate{"lesson-pass-rate",
                     "lesson pass rate per condition (95 % Wilson interval)",
                     "condition",
                     "passed [fraction of sessions]",
                     conditions,
                     {},
                     true};
  ErrorBarChart points{"lesson-points",
                       "lesson points per condition (mean, 95 % CI)",
                       "condition",
                       "points",
                       conditions,
                       {},
                       true};
  for (std::size_t j = 0; j < lessons.size(); ++j) {
    ErrorSeries r{lessons[j], paletteColour(j), {}}, p{lessons[j], paletteColour(j), {}};
    for (const auto& st : stats) {
      if (st.lesson != lessons[j]) continue;
      r.points.push_back({st.condition, st.pass_rate, st.pass_lo, st.pass_hi,
                          std::to_string(st.passed) + "/" + std::to_string(st.n)});
      p.points.push_back(meanPoint(st.condition, st.score_mean, st.score_sd, st.n));
    }
    rate.series.push_back(std::move(r));
    points.series.push_back(std::move(p));
  }
  return "<h2 id=\"lessons\">Lessons</h2>\n<div class=\"grid\">" + errorBarChartSvg(rate, 492, 270) +
         errorBarChartSvg(points, 492, 270) + "</div>\n" + lessonTableHtml(stats);
}

// A metric's mean and interval in a condition: the t interval, or for counts the exact Poisson one.
ErrorPoint conditionInterval(const recordings::ConditionStats& st, std::size_t m) {
  auto p = meanPoint(st.condition, st.mean[m], st.sd[m], st.n_defined[m]);
  if (std::string_view(recordings::analysisColumnUnit(m)) == "count" && st.mean[m] && st.n_defined[m] > 0) {
    const auto [lo, hi] = recordings::poissonMeanCi95(
        std::round(*st.mean[m] * static_cast<double>(st.n_defined[m])), st.n_defined[m]);
    p.lo = lo, p.hi = hi;
  }
  return p;
}

std::string conditionCharts(const std::vector<recordings::ConditionStats>& stats) {
  std::vector<std::string> conditions;
  for (const auto& st : stats) conditions.push_back(st.condition);
  std::string html = "<div class=\"grid\">";
  for (std::size_t m = 0; m < recordings::analysisColumnCount(); ++m) {
    const std::string name = recordings::analysisColumnName(m), unit = recordings::analysisColumnUnit(m);
    ErrorBarChart c;
    c.id = "metric-" + name;
    c.title = name;
    c.x_label = "condition";
    c.y_label = name + " [" + unit + "]";
    c.categories = conditions;
    ErrorSeries ser{
        unit == "count" ? "mean, 95 % Poisson interval" : "mean \u00b1 95 % CI", paletteColour(0), {}};
    for (const auto& st : stats) {
      if (!st.mean[m]) continue;
      ser.points.push_back(conditionInterval(st, m));
    }
    if (ser.points.empty()) continue;  // defined for no session (no airways, never stopped)
    c.series.push_back(std::move(ser));
    html += errorBarChartSvg(c, 492, 270);
  }
  return html + "</div>\n";
}

std::string conditionTable(const std::vector<recordings::ConditionStats>& stats) {
  Table ct{{"metric", "unit"}, {}, ""};
  for (const auto& st : stats)
    ct.head.push_back((st.condition.empty() ? std::string("(none)") : st.condition) + " (" +
                      std::to_string(st.n_sessions) + ")");
  for (std::size_t m = 0; m < recordings::analysisColumnCount(); ++m) {
    if (std::none_of(stats.begin(), stats.end(), [&](const auto& st) { return st.mean[m].has_value(); }))
      continue;
    std::vector<std::string> row = {esc(recordings::analysisColumnName(m)),
                                    esc(recordings::analysisColumnUnit(m))};
    for (const auto& st : stats) {
      const auto p = conditionInterval(st, m);
      row.push_back(!st.mean[m]
                        ? "n/a"
                        : num(p.value) + (p.hi > p.lo ? " [" + num(p.lo) + ", " + num(p.hi) + "]" : "") +
                              " (n " + std::to_string(st.n_defined[m]) + ")");
    }
    ct.rows.push_back(row);
  }
  return tableHtml(ct);
}

std::string conditionSection(const std::vector<recordings::ConditionStats>& stats) {
  return "<h2 id=\"conditions\">Per condition: mean and 95 % confidence interval</h2>\n"
         "<p class=\"note\">Each point: the mean over the condition's sessions where the metric is defined "
         "(n); the bar: mean &plusmn; t<sub>0.975, n&minus;1</sub> sd / &radic;n (none for n &lt; 2), except "
         "for counts (unit <code>count</code>), whose bar is the exact Poisson (Garwood) interval of the "
         "mean "
         "count, never below zero. Pooled over participants: the paired comparison above is the test of the "
         "conditions. The columns of docs/metrics.md (metrics, airspace, haptic cues), recomputed from each "
         "session's frames as analyze does.</p>\n" +
         conditionCharts(stats) + conditionTable(stats);
}

std::string sessionsTable(const std::vector<FolderSession>& sessions) {
  Table st{{"file", "scenario", "participant", "condition", "assist", "status", "outcome", "collisions",
            "min separation [m]", "completion time [s]"},
           {},
           ""};
  for (const auto& s : sessions) {
    st.rows.push_back({esc(s.a.path), esc(s.scenario), esc(s.a.participant), esc(s.a.condition),
                       s.a.assist ? "on" : "off", esc(s.a.status),
                       "<span class=\"" + esc(s.outcome) + "\">" + esc(s.outcome) + "</span>",
                       opt(column(s.a, "collisions")), opt(column(s.a, "min_separation")),
                       opt(column(s.a, "completion_time"))});
  }
  return "<h2 id=\"sessions\">Sessions</h2>\n" + tableHtml(st);
}

// The sessions' sections: paired comparison, per-condition charts, lessons, the table of sessions.
std::string sessionSections(const std::string& dir, const std::vector<FolderSession>& sessions) {
  std::vector<recordings::AnalyzedSession> analyzed;
  for (const auto& s : sessions) analyzed.push_back(s.a);
  // The experiment's order of its conditions (a results folder's study.json), not the alphabet's.
  std::vector<std::string> order;
  if (recordings::isStudyFolder(dir)) {
    try {
      order = recordings::readStudyFolder(dir).conditions;
    } catch (const ConfigError&) {
    }  // the study status section says what is wrong with it
  }
  return pairedSection(analyzed, order) + conditionSection(recordings::byCondition(analyzed, order)) +
         lessonSection(sessions) + sessionsTable(sessions);
}

// Every regular file below dir, in name order (skip: a folder not to enter).
std::vector<fs::path> folderFiles(const std::string& dir, const std::string& skip) {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::path skip_path = skip.empty() ? fs::path() : fs::weakly_canonical(skip, ec);
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    // A link loop (a.json -> b.json -> a.json) or a dangling link is neither: skipped, never an error.
    std::error_code entry;
    if (it->is_directory(entry) && !skip_path.empty() &&
        fs::weakly_canonical(it->path(), entry) == skip_path) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(entry)) files.push_back(it->path());
  }
  if (ec) throw ConfigError(dir, "", "", "cannot be listed: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

// A session of the folder: a results folder's cell from its index where it holds it whole
// (study::analyzedFromIndex: the frames of a 30 MB session are parsed only when the index cannot stand for
// them), else from its frames.
FolderSession folderSession(const fs::path& p, const std::string& rel, const study::IndexedCells& index,
                            bool& from_index) {
  auto indexed = index.analyzed(p.string(), rel);
  from_index = indexed.has_value();
  auto r = indexed ? std::move(*indexed) : study::analyzeSessionFile(p.string());
  FolderSession s;
  s.a = std::move(r.a);
  s.a.path = rel;
  s.scenario = r.header.scenario.name;
  s.outcome = r.summary.outcome;
  s.lesson = std::move(r.lesson);
  return s;
}

FolderContent readFolder(const std::string& dir, const std::string& skip) {
  const auto files = folderFiles(dir, skip);
  FolderContent c;
  c.files = files.size();
  // Unreadable: every session from its frames (the status section says why).
  const auto index = recordings::isStudyFolder(dir) ? study::IndexedCells::read(dir) : study::IndexedCells{};
  std::error_code ec;
  for (const auto& p : files) {
    const std::string rel = fs::relative(p, dir, ec).string();
    const std::string head = recordings::sessionFileName(p.filename().string()) ? peek(p) : "";
    if (declaresFormat(head, "pavtrainer-session")) {
      bool from_index = false;
      c.sessions.push_back(folderSession(p, rel, index, from_index));
      c.from_index += from_index ? 1 : 0;
    } else if (declaresFormat(head, "pavtrainer-safety")) {
      c.safety.emplace_back(p, recordings::flattenJsonFile(p.string()));
    } else {
      c.ignored.push_back(rel);
    }
  }
  if (auto leaves = studySafety(dir); !leaves.empty())
    c.safety.emplace_back(fs::path(dir) / "safety", std::move(leaves));
  return c;
}

}  // namespace

std::string folderReportHtml(const std::string& dir, const std::string& skip, const ReportOptions&) {
  const auto c = readFolder(dir, skip);
  if (c.sessions.empty() && c.safety.empty()) {
    throw ConfigError(
        dir, "", "(" + std::to_string(c.files) + " files)",
        "holds no session (\"pavtrainer-session\") and no safety suite output (\"pavtrainer-safety\")");
  }
  std::string html = pageHead("PAV Trainer: " + dir);
  html += "<h1>" + esc(dir) + "</h1>\n<p class=\"note\">" + std::to_string(c.sessions.size()) +
          " sessions (" + std::to_string(c.from_index) +
          " of them from the study index, the rest from their frames), " + std::to_string(c.safety.size()) +
          " safety suite outputs, " + std::to_string(c.ignored.size()) + " other files.</p>\n";
  html += studyStatusSection(dir);
  if (!c.sessions.empty()) html += sessionSections(dir, c.sessions);
  std::error_code ec;
  if (!c.safety.empty()) {
    html += "<h2 id=\"safety\">Safety suite</h2>\n";
    for (std::size_t i = 0; i < c.safety.size(); ++i)
      html += safetySection(c.safety[i].first, fs::relative(c.safety[i].first, dir, ec).string(),
                            c.safety[i].second, i);
  }
  if (!c.ignored.empty()) {
    std::string list;
    for (std::size_t i = 0; i < c.ignored.size() && i < 50; ++i) list += (i ? ", " : "") + c.ignored[i];
    html += "<p class=\"note\">Not read (neither a session nor a safety output): " + esc(list) +
            (c.ignored.size() > 50 ? ", ..." : "") + "</p>\n";
  }
  return html + pageFoot("");
}

}  // namespace pav::report

// One read of a session for everything its readers compute from it: the summary with its metrics and debrief
// (RunningSummary), the airspace metrics, the haptic cue statistics and a lesson session's result. analyze,
// report, progress and the study index all take their numbers from this pass, so they cannot differ.
// Definitions: docs/metrics.md, docs/lessons.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "haptics/stats.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"

namespace pav::recordings {

/// What the pass computes (all of it by default): a reader that shows a part only skips the rest's work.
struct SessionAnalysisOptions {
  MetricsOptions metrics;
  bool summary = true;  // the summary, its metrics and debrief
  bool airspace =
      true;          // the airspace metrics of a scenario with an airspace or traffic (they need every frame)
  bool cues = true;  // the cue statistics of a session flown with a haptic law
  bool lesson = true;  // a lesson session's result (its header's lesson)
};

/// What one read of a session gives.
struct AnalyzedFile {
  AnalyzedSession a;  // factors, status, metrics, airspace, cues; a.path is the path as given
  Summary summary;    // recomputed from the frames and events
  Session header;     // the header (no frames, no events)
  std::optional<LessonSpec> lesson_spec;  // a lesson session's lesson, from its header
  std::optional<LessonResult> lesson;     // its result, recomputed
};

/// The pass as a streaming reader's visitor (memory grows with the session's length only for a scenario with
/// an airspace or traffic, whose metrics need every frame). A reader with more to do per frame (the report's
/// charts) forwards its calls here.
class SessionAnalysis : public SessionVisitor {
 public:
  explicit SessionAnalysis(SessionAnalysisOptions options = {});
  SessionAnalysis(const SessionAnalysis&) = delete;  // the running summary refers to header_'s scenario
  SessionAnalysis& operator=(const SessionAnalysis&) = delete;
  void header(const Session& h) override;
  void frame(const Frame& f) override;
  void event(const Event& e) override;
  void status(const std::string& s) override { status_ = s; }
  void tlx(const Tlx& t) override { tlx_ = t; }
  void sagat(const Sagat& g) override { sagat_ = g; }

  /// After the read: what it found, a.path set to path.
  AnalyzedFile result(const std::string& path) const;

 private:
  SessionAnalysisOptions options_;
  Session header_;
  std::optional<RunningSummary> running_;
  std::optional<LessonSpec> lesson_spec_;
  std::optional<LessonEvaluator> lesson_;
  bool keep_frames_ = false, cues_on_ = false;
  std::vector<Frame> frames_;
  std::vector<Event> events_;
  std::vector<haptics::CueSample> cues_;
  std::string status_ = "completed";
  std::optional<Tlx> tlx_;
  std::optional<Sagat> sagat_;
};

/// Reads the session at path in one pass, one frame at a time. Throws ConfigError naming the file for one
/// that is not a readable session (or whose lesson copy is not a valid lesson).
AnalyzedFile analyzeSessionFile(const std::string& path, const SessionAnalysisOptions& options = {});

}  // namespace pav::recordings

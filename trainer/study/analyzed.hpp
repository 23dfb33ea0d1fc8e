// One session file read once for analysis: its metrics, airspace metrics, haptic cue statistics, factors and
// lesson result, as analyze, report and the study index all give them (docs/metrics.md).
#pragma once

#include <optional>
#include <string>

#include "recordings/analysis.hpp"
#include "recordings/lesson.hpp"
#include "recordings/metrics.hpp"
#include "recordings/session.hpp"

namespace pav::study {

struct AnalyzedFile {
  recordings::AnalyzedSession a;         // a.path is the path as given
  recordings::Summary summary;           // recomputed from the frames and events
  recordings::Session header;            // the header (no frames, no events)
  std::optional<recordings::LessonResult> lesson;  // a lesson session's result, recomputed
};

/// Reads the session at path in one pass, one frame at a time (memory grows with its length only for a
/// scenario with an airspace or traffic, whose metrics need every frame). Throws recordings::ConfigError
/// naming the file for one that is not a readable session.
AnalyzedFile analyzeSessionFile(const std::string& path, const recordings::MetricsOptions& options = {});

}  // namespace pav::study

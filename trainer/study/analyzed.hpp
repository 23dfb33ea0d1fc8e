// One session file read once for analysis: its metrics, airspace metrics, haptic cue statistics, factors and
// lesson result, as analyze, report and the study index all give them (docs/metrics.md).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/session/session.hpp"
#include "trainer/study/index.hpp"

namespace pav::study {

struct AnalyzedFile {
  recordings::AnalyzedSession a;                   // a.path is the path as given
  recordings::Summary summary;                     // recomputed from the frames and events
  recordings::Session header;                      // the header (no frames, no events)
  std::optional<recordings::LessonResult> lesson;  // a lesson session's result, recomputed
};

/// Reads the session at path in one pass, one frame at a time (memory grows with its length only for a
/// scenario with an airspace or traffic, whose metrics need every frame). Throws recordings::ConfigError
/// naming the file for one that is not a readable session.
AnalyzedFile analyzeSessionFile(const std::string& path, const recordings::MetricsOptions& options = {});

/// A results folder's session from the study index instead of its frames, when the index can stand for it:
/// its row is done with the config_hash of the session's header, and the index holds every column (what
/// analyzeSessionFile gave when the cell finished: an index from before the airspace and cue columns does
/// not). Reads the header and the summary's status and outcome only. nullopt otherwise (a lesson session
/// too: its result is recomputed from its frames), for the caller to read the frames.
std::optional<AnalyzedFile> analyzedFromIndex(const std::string& path, const CellRow& row,
                                              const std::map<std::string, std::optional<double>>& columns);

}  // namespace pav::study

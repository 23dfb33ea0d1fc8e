// A results folder's session for analysis: from the study index when it holds the cell whole, else from its
// frames (recordings/analysis/session_analysis.hpp, the one pass analyze, report and progress use).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/session_analysis.hpp"
#include "recordings/session/session.hpp"
#include "trainer/study/index.hpp"

namespace pav::study {

using AnalyzedFile = recordings::AnalyzedFile;

/// The session at path read once, with these metrics options (recordings::analyzeSessionFile).
inline AnalyzedFile analyzeSessionFile(const std::string& path,
                                       const recordings::MetricsOptions& options = {}) {
  recordings::SessionAnalysisOptions o;
  o.metrics = options;
  return recordings::analyzeSessionFile(path, o);
}

/// A results folder's session from the study index instead of its frames, when the index can stand for it:
/// its row is done with the config_hash of the session's header, and the index holds every column (what
/// analyzeSessionFile gave when the cell finished: an index from before the airspace and cue columns does
/// not). Reads the header and the summary's status and outcome only. nullopt otherwise (a lesson session
/// too: its result is recomputed from its frames), for the caller to read the frames.
std::optional<AnalyzedFile> analyzedFromIndex(const std::string& path, const CellRow& row,
                                              const std::map<std::string, std::optional<double>>& columns);

/// A results folder's study index (DIR/study.sqlite) as the analysis reads it: what can stand for a cell's
/// frames.
struct IndexedCells {
  std::map<std::string, CellRow> rows;  // by session: its path relative to the folder
  std::map<std::int64_t, std::map<std::string, std::optional<double>>> columns;  // by cell
  /// Reads dir's index; empty when there is none or it cannot be read (the status lines say why).
  static IndexedCells read(const std::string& dir);
  /// The session at path (rel: relative to the folder) from the index, when it can stand for the frames.
  std::optional<AnalyzedFile> analyzed(const std::string& path, const std::string& rel) const;
};

}  // namespace pav::study

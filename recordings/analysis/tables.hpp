// analyze's per-session lines (beside the per-condition table of recordings/analysis/analysis.hpp): the
// haptic cue statistics and the airspace metrics of the sessions that have them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "haptics/stats.hpp"
#include "recordings/analysis/airspace_metrics.hpp"

namespace pav::recordings {

/// One session's cue statistics for analyze's table: kept instead of the session, so analyze holds no frames.
struct SessionCueStats {
  std::string path;
  std::string law;
  haptics::CueStats stats;
};

/// analyze's lines about the cues of the sessions that have them ("" when none has).
std::string cueStatsTable(const std::vector<SessionCueStats>& sessions);

/// analyze's lines about the airspace metrics (path, metrics) of the sessions that have an airspace or
/// traffic
/// ("" when none has).
std::string airspaceTable(const std::vector<std::pair<std::string, AirspaceMetrics>>& sessions);

}  // namespace pav::recordings

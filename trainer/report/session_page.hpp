// The report's page of one session (docs/report.md): its facts, the maps, the time series of the forces,
// commands and haptic cue, the events, the outcome and metrics, a lesson's result.
#pragma once

#include <string>

#include "trainer/report/decimation.hpp"

namespace pav::report {

/// The page of one session file, read once with the streaming reader (memory does not grow with the
/// session's length, except for scenarios with an airspace or traffic, whose metrics need every frame, as in
/// analyze). Throws ConfigError naming the file for anything that is not a readable session.
std::string sessionReportHtml(const std::string& session_path, const ReportOptions& options = {});

}  // namespace pav::report

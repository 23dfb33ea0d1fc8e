// The report's page of a folder (docs/report.md): a results folder's study status, the within-subject
// comparison, per-condition charts of every metric, lessons, a table per session, safety suite outputs.
#pragma once

#include <string>

#include "trainer/report/decimation.hpp"

namespace pav::report {

/// The page of a folder, searched recursively (in name order; skip: a folder not to enter, the report's own):
/// files whose first 64 KB say "pavtrainer-session" are sessions (per-condition charts of every metric, mean
/// and 95 % CI, and a table per session), "pavtrainer-safety" a safety suite's --json output (its table and
/// the collision rate with Wilson intervals). Other files are listed as ignored. ConfigError when a session
/// or safety file is unreadable, or when the folder holds neither.
std::string folderReportHtml(const std::string& dir, const std::string& skip = "",
                             const ReportOptions& options = {});

}  // namespace pav::report

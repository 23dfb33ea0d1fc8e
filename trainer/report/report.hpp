// `pavtrainer report`: one self-contained HTML page (inline SVG, inline CSS, no script, nothing fetched) of a
// session or of a folder of sessions (a batch, a safety suite's --json output). docs/report.md.
//
// The pages: session_page.hpp, folder_page.hpp; their parts: html.hpp (skeleton, tables), map_svg.hpp (the
// maps, a function per layer), safety_section.hpp, svg.hpp (charts), decimation.hpp (long sessions).
#pragma once

#include <string>

#include "trainer/report/decimation.hpp"
#include "trainer/report/folder_page.hpp"
#include "trainer/report/session_page.hpp"

namespace pav::report {

/// Writes OUT_DIR/index.html of input (a session file or a folder); OUT_DIR is created if missing (its parent
/// must exist). Refused (ConfigError, exit 2, nothing written) before any work: a missing input, an input
/// that is neither a regular file nor a folder, an out that is a file or the input folder itself; the page is
/// built in memory and written atomically, so a failure leaves nothing (a folder it created is removed).
/// Returns the page's path.
std::string writeReport(const std::string& input, const std::string& out_dir,
                        const ReportOptions& options = {});

}  // namespace pav::report

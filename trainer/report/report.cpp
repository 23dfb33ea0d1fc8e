#include "trainer/report/report.hpp"

#include <filesystem>
#include <vector>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/output_policy.hpp"

namespace pav::report {

namespace fs = std::filesystem;
using recordings::ConfigError;

std::string writeReport(const std::string& input, const std::string& out_dir, const ReportOptions& options) {
  std::error_code ec;
  const auto in_status = fs::status(input, ec);
  if (!fs::exists(in_status)) throw ConfigError(input, "", "", "does not exist");
  const bool folder = fs::is_directory(in_status);
  if (!folder && !fs::is_regular_file(in_status)) {
    throw ConfigError(input, "", "", "is neither a session file nor a folder (a device, fifo or socket)");
  }
  if (out_dir.empty()) throw ConfigError("(command line)", "--out", "\"\"", "must name a folder");
  const auto out_status = fs::status(out_dir, ec);
  const bool existed = fs::exists(out_status);
  if (existed && !fs::is_directory(out_status)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "is a file, not a folder (the report is OUT/index.html)");
  }
  if (existed && fs::equivalent(out_dir, input, ec)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "is the input folder: name another folder for the report");
  }
  const fs::path parent = fs::absolute(out_dir, ec).parent_path();
  if (!existed && !fs::is_directory(parent, ec)) {
    throw ConfigError("(command line)", "--out", out_dir,
                      "cannot be created: " + parent.string() + " is not a folder");
  }
  const std::string index = (fs::path(out_dir) / "index.html").string();
  std::vector<std::string> inputs;
  if (!folder) inputs.push_back(input);
  // An existing OUT/index.html is replaced (a derived output) unless it is not a regular file or is the
  // input.
  if (existed) recordings::checkOutputs(inputs, {{"--out", index, recordings::OutputKind::kDerived}}, false);
  // Built whole before anything is written: a bad session leaves no folder and no page.
  const std::string html =
      folder ? folderReportHtml(input, out_dir, options) : sessionReportHtml(input, options);
  if (!existed && !fs::create_directory(out_dir, ec) && ec) {
    throw ConfigError("(command line)", "--out", out_dir, "cannot be created: " + ec.message());
  }
  try {
    recordings::writeFileAtomically(index, html);
  } catch (...) {
    if (!existed) fs::remove(out_dir, ec);
    throw;
  }
  return index;
}

}  // namespace pav::report

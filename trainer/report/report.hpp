// `pavtrainer report`: one self-contained HTML page (inline SVG, inline CSS, no script, nothing fetched) of a
// session or of a folder of sessions (a batch, a safety suite's --json output). docs/report.md.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pav::report {

/// How much of a long session the page draws (docs/report.md#size).
struct ReportOptions {
  // Each time series is cut into about this many buckets of consecutive frames; a bucket is drawn by its
  // minimum and its maximum (in their time order), so a spike of one frame survives at any length.
  std::size_t time_buckets = 600;
  std::size_t path_points = 2000;   // trajectory samples: every k-th frame (k from the header) and the last
  std::size_t listed_events = 200;  // rows of the events table (the timeline draws every event)
};

/// The min/max decimation of one series: values in time order, at most two kept per bucket of
/// frames_per_bucket values (one when frames_per_bucket is 1). Non-finite values are skipped; a bucket of
/// nothing but them is kept as one NaN (a break in the line).
class MinMaxDecimator {
 public:
  explicit MinMaxDecimator(std::size_t frames_per_bucket)
      : per_bucket_(frames_per_bucket ? frames_per_bucket : 1) {}
  void add(double t, double y);
  /// Ends the last, partial bucket.
  void finish();
  const std::vector<double>& t() const { return t_; }
  const std::vector<double>& y() const { return y_; }

 private:
  void flush();
  std::size_t per_bucket_, n_ = 0;
  double t_min_ = 0, y_min_ = 0, t_max_ = 0, y_max_ = 0, t_first_ = 0;
  bool any_finite_ = false;
  std::vector<double> t_, y_;
};

/// Frames per bucket for a session of about expected_frames frames: ceil(expected / buckets), at least 1.
std::size_t framesPerBucket(std::size_t expected_frames, std::size_t buckets);

/// The page of one session file, read once with the streaming reader (memory does not grow with the
/// session's length, except for scenarios with an airspace or traffic, whose metrics need every frame, as in
/// analyze). Throws ConfigError naming the file for anything that is not a readable session.
std::string sessionReportHtml(const std::string& session_path, const ReportOptions& options = {});

/// The page of a folder, searched recursively (in name order; skip: a folder not to enter, the report's own):
/// files whose first 64 KB say "pavtrainer-session" are sessions (per-condition charts of every metric, mean
/// and 95 % CI, and a table per session), "pavtrainer-safety" a safety suite's --json output (its table and
/// the collision rate with Wilson intervals). Other files are listed as ignored. ConfigError when a session
/// or safety file is unreadable, or when the folder holds neither.
std::string folderReportHtml(const std::string& dir, const std::string& skip = "",
                             const ReportOptions& options = {});

/// Writes OUT_DIR/index.html of input (a session file or a folder); OUT_DIR is created if missing (its parent
/// must exist). Refused (ConfigError, exit 2, nothing written) before any work: a missing input, an input
/// that is neither a regular file nor a folder, an out that is a file or the input folder itself; the page is
/// built in memory and written atomically, so a failure leaves nothing (a folder it created is removed).
/// Returns the page's path.
std::string writeReport(const std::string& input, const std::string& out_dir,
                        const ReportOptions& options = {});

}  // namespace pav::report

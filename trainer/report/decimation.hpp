// How much of a long session the report draws (docs/report.md#size): its options and the min/max decimation
// of a time series.
#pragma once

#include <cstddef>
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

}  // namespace pav::report

// The debrief's post-flight statistics (Summary::debrief), computed frame by frame: summarize over a span and
// RunningSummary both feed this one accumulator, so the two cannot drift apart. Definitions: docs/lessons.md.
#pragma once

#include <optional>

#include "recordings/session/session.hpp"

namespace pav::recordings {

class DebriefAccumulator {
 public:
  /// Frames in time order.
  void frame(const Frame& f);
  /// The debrief; the parts the summary already holds (max altitude, duration, assist share, min clearance)
  /// are taken from it.
  Debrief finish(const Summary& summary) const;

 private:
  bool any_ = false, last_in_field_ = false;
  double last_t_ = 0.0, last_dt_ = 0.0;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  double max_speed_ = 0.0, distance_ = 0.0, in_field_ = 0.0;
  std::optional<double> closest_traffic_;
};

/// A frame's extra field by name; none when absent or null.
std::optional<double> frameExtra(const Frame& f, const char* name);

}  // namespace pav::recordings

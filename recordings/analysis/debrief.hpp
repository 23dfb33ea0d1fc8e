// The debrief's post-flight statistics (Summary::debrief), computed frame by frame: summarize over a span and
// RunningSummary both feed this one accumulator, so the two cannot drift apart. Definitions: docs/lessons.md.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "recordings/session/session.hpp"

namespace pav::recordings {

class DebriefAccumulator {
 public:
  /// start_W: the scenario's initial position, where a reset puts the vehicle back.
  explicit DebriefAccumulator(const Eigen::Vector3d& start_W = Eigen::Vector3d::Zero()) : start_W_(start_W) {}
  /// Frames in time order.
  void frame(const Frame& f);
  /// Events, before or after the frames: a vehicle_reset's jump back to the start is not flown distance.
  void event(const Event& e);
  /// The debrief; the parts the summary already holds (max altitude, duration, assist share, min clearance)
  /// are taken from it.
  Debrief finish(const Summary& summary) const;

 private:
  bool any_ = false, last_in_field_ = false;
  double last_t_ = 0.0, last_dt_ = 0.0;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  double max_speed_ = 0.0, distance_ = 0.0, in_field_ = 0.0;
  std::optional<double> closest_traffic_;
  // The steps that ended exactly at the start (where a reset lands: rare otherwise), by tick, and the ticks
  // of the resets: finish() takes the resets' steps out of the distance.
  Eigen::Vector3d start_W_;
  std::vector<std::pair<std::int64_t, double>> to_start_;
  std::vector<std::int64_t> resets_;
};

/// A frame's extra field by name; none when absent or null.
std::optional<double> frameExtra(const Frame& f, const char* name);

}  // namespace pav::recordings

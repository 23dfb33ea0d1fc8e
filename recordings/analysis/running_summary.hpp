// The session summary computed frame by frame, with memory that does not grow with the session's length:
// what a recording of any length, `recover` and a streaming reader use instead of holding every frame.
//
// It gives the bits recordings::summarize gives for the same frames and events (the same formulas, in the
// same order of operations; docs/metrics.md); tests/recordings/running_summary_test.cpp holds the two equal
// on hand-built traces and recorded sessions. summarize over a span stays the reference (metrics.cpp), this
// follows it: a change to a metric there must be made here too, or that test fails.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recordings/analysis/debrief.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/session/session.hpp"

namespace pav::recordings {

class RunningSummary {
 public:
  explicit RunningSummary(const Scenario& scenario, const MetricsOptions& options = {});

  /// Frames in time order (as every reader checks them); events in any order.
  void frame(const Frame& f);
  void event(const Event& e);
  /// The summary so far, as summarize(scenario, frames, events, status) gives it. May be called again.
  Summary summary(const std::string& status) const;
  std::size_t frames() const { return n_; }

 private:
  struct Axis {  // a reversal counter of one stick axis (metrics.cpp: reversals)
    int count = 0, direction = 0;
    double extreme = 0.0;
  };
  struct Sums {  // what the frames weighted by their dt add up to (metrics.cpp: computeMetrics)
    double sum_r2 = 0, sum_p2 = 0, assist = 0, pilot = 0, total_t = 0, below_clearance_s = 0;
  };
  // What of the newest frame is still to be weighed by its dt (known when the next frame arrives, or at the
  // end), and what the next frame compares with.
  struct Pending {
    double t_s = 0, raw_roll = 0, raw_pitch = 0, assist = 0, pilot = 0;
    std::optional<double> clearance_m;
    Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
    bool in_contact = false;
  };
  static void weigh(Sums& sums, const Pending& f, double dt, const MetricsOptions& o);

  const Scenario& scenario_;
  MetricsOptions options_;
  double tilt_;
  double last_x_;                  // beyond this x every obstacle is passed (with the hull)
  std::vector<std::size_t> by_x_;  // obstacles sorted by their centre's x: the footprint test looks near
  double max_half_x_ = 0.0;

  std::size_t n_ = 0;
  std::optional<Pending> last_;  // the newest frame
  double before_last_t_ = 0.0;   // t of the frame before it (the last frame's dt)
  Sums sums_;
  int assisted_ = 0, opposed_ = 0;
  std::optional<double> min_separation_, min_ttc_, min_closest_;
  // (tick, clearance) while stopped in the SOI and not in contact: the stand-off's median, over the ticks
  // before the first collision (known from the events, which may come after the frames).
  std::vector<std::pair<std::int64_t, double>> held_;
  Axis roll_, pitch_;
  // clearanceMinima
  int minima_ = 0;
  bool falling_ = true;
  std::optional<double> extreme_c_;
  int sign_count_[2] = {0, 0}, sign_last_[2] = {0, 0};  // signReversals of F_rep x, y
  std::optional<double> completion_t_;
  double max_altitude_ = 0.0;
  std::optional<StopPoint> stop_;
  bool over_footprint_ = false, below_top_ = false;  // climbed_over's two facts over all frames
  int collisions_ = 0, ground_contacts_ = 0;
  std::int64_t first_collision_tick_ = std::numeric_limits<std::int64_t>::max();
  bool any_impact_ = false, impact_speed_unknown_ = false;
  std::optional<double> max_impact_speed_;
  DebriefAccumulator debrief_;  // the same accumulator summarize uses
};

}  // namespace pav::recordings

// The session summary computed frame by frame, with memory that does not grow with the session's length:
// what a recording of any length, `recover`, a streaming reader and summarize over a span (metrics.hpp) all
// use, so the formulas of docs/metrics.md exist once. tests/recordings/running_summary_test.cpp holds them
// against a reference written over the whole span of frames.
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
  // Direction changes of a stick axis that count only after it moved more than the threshold since the last
  // extreme (tremor and noise are no reversal).
  struct Reversals {
    int count = 0, direction = 0;  // +1 rising, -1 falling, 0 not yet moved
    double extreme = 0.0;          // the start, then the latest peak or trough
    void step(double x, double threshold);
  };
  // Local minima of clearance inside the SOI, each confirmed by a recovery of at least h (hysteresis).
  struct Minima {
    int count = 0;
    bool falling = true;
    std::optional<double> extreme;  // the running minimum while falling, maximum while rising
    void step(double c, double h);
  };
  // Sign changes of one force axis between values beyond eps.
  struct SignChanges {
    int count = 0, last = 0;
    void step(double v, double eps);
  };
  struct Sums {  // what the frames weighted by their dt add up to
    double sum_r2 = 0, sum_p2 = 0, assist = 0, pilot = 0, total_t = 0, below_clearance_s = 0;
  };
  // What of the newest frame is still to be weighed by its dt (each frame holds until the next; the last
  // one for the dt before it), and what the next frame compares with.
  struct Pending {
    double t_s = 0, raw_roll = 0, raw_pitch = 0, assist = 0, pilot = 0;
    std::optional<double> clearance_m;
    Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
    bool in_contact = false;
  };
  static void weigh(Sums& sums, const Pending& f, double dt, const MetricsOptions& o);

  // The steps of frame(), each over the new frame and what came before it.
  void assistAgreement(const Frame& f, double assist);
  void clearanceFacts(const Frame& f);
  void signalReversals(const Frame& f);
  void taskFacts(const Frame& f);
  void footprintFacts(const Frame& f);
  // The steps of summary().
  Metrics metrics() const;
  void impacts(Summary& s) const;
  void obstaclesPassed(Summary& s) const;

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
  Reversals roll_, pitch_;
  Minima minima_;
  SignChanges force_x_, force_y_;
  std::optional<double> completion_t_;
  double max_altitude_ = 0.0;
  std::optional<StopPoint> stop_;
  bool over_footprint_ = false, below_top_ = false;  // climbed_over's two facts over all frames
  int collisions_ = 0, ground_contacts_ = 0;
  std::int64_t first_collision_tick_ = std::numeric_limits<std::int64_t>::max();
  bool any_impact_ = false, impact_speed_unknown_ = false;
  std::optional<double> max_impact_speed_;
  DebriefAccumulator debrief_;
};

}  // namespace pav::recordings

// Real-time pacing for interactive sessions: the Pacing component of trainer/session/recorded.cpp waits here
// until the wall clock reaches the simulated time. Outside the simulation:
// nothing it measures feeds back into a tick.
#pragma once

#include <chrono>
#include <cstdint>

namespace pav::trainer {

class RealTimePacer {
 public:
  /// speed: simulated seconds per wall second (1 = real time). A lag beyond max_lag_s is dropped rather
  /// than caught up, so the pilot never sees the simulation race ahead after a stall.
  explicit RealTimePacer(double speed = 1.0, double max_lag_s = 0.1);
  /// Waits until the wall clock reaches simulated time t_s (the first call starts the clock).
  void operator()(double t_s);
  /// Calls that found the wall clock already past their time by more than max_lag_s (the clock was reset).
  std::int64_t overruns() const { return overruns_; }
  /// The largest lag seen, s of wall time.
  double maxLag_s() const { return max_lag_s_seen_; }

 private:
  using Clock = std::chrono::steady_clock;
  double speed_, max_lag_s_;
  bool started_ = false;
  Clock::time_point start_;
  double start_t_s_ = 0.0;
  std::int64_t overruns_ = 0;
  double max_lag_s_seen_ = 0.0;
};

}  // namespace pav::trainer

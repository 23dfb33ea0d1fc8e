#include "trainer/session/pacer.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace pav::trainer {

RealTimePacer::RealTimePacer(double speed, double max_lag_s) : speed_(speed), max_lag_s_(max_lag_s) {
  if (!(speed_ > 0.0) || !(max_lag_s_ >= 0.0))
    throw std::invalid_argument("pacer: speed must be > 0, lag >= 0");
}

void RealTimePacer::operator()(double t_s) {
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
    start_t_s_ = t_s;
    return;
  }
  const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>((t_s - start_t_s_) / speed_));
  if (now < due) {
    std::this_thread::sleep_until(due);
    return;
  }
  const double lag = std::chrono::duration<double>(now - due).count();
  max_lag_s_seen_ = std::max(max_lag_s_seen_, lag);
  if (lag > max_lag_s_) {
    // Re-anchor: from here the simulation runs at real time again instead of bursting to catch up.
    ++overruns_;
    start_ = now;
    start_t_s_ = t_s;
  }
}

}  // namespace pav::trainer

// Cue statistics over a session (what `pavtrainer analyze` reports for a session flown with a haptic law).
#pragma once

#include <array>
#include <cstddef>
#include <span>

namespace pav::haptics {

/// One frame's recorded cue.
struct CueSample {
  std::array<double, 3> axes{0.0, 0.0, 0.0};  // [roll, pitch, throttle], full scale
  double intensity = 0.0;
  bool saturated = false;
};

/// A sign reversal is a change of an axis's sign between values beyond this magnitude (full scale): a cue
/// that only dwells near zero does not count.
inline constexpr double kReversalDeadband = 1e-3;

struct CueStats {
  std::size_t frames = 0;
  std::array<double, 3> mean_abs{0.0, 0.0, 0.0}, max_abs{0.0, 0.0, 0.0};  // per axis
  double mean_intensity = 0.0, max_intensity = 0.0;
  double time_active_s = 0.0;     // intensity > 0
  double time_saturated_s = 0.0;  // a target clipped
  std::array<int, 3> sign_reversals{0, 0, 0};
  int sign_reversals_total = 0;
};

/// The statistics of frames one control period dt_s apart.
CueStats cueStatistics(std::span<const CueSample> samples, double dt_s);

}  // namespace pav::haptics

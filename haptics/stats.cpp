#include "haptics/stats.hpp"

#include <algorithm>
#include <cmath>

namespace pav::haptics {

CueStats cueStatistics(std::span<const CueSample> samples, double dt_s) {
  CueStats s;
  s.frames = samples.size();
  if (samples.empty()) return s;
  std::array<int, 3> last_sign{0, 0, 0};
  for (const CueSample& c : samples) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = std::abs(c.axes[i]);
      s.mean_abs[i] += a;
      s.max_abs[i] = std::max(s.max_abs[i], a);
      if (a > kReversalDeadband) {
        const int sign = c.axes[i] > 0.0 ? 1 : -1;
        if (last_sign[i] != 0 && sign != last_sign[i]) ++s.sign_reversals[i];
        last_sign[i] = sign;
      }
    }
    s.mean_intensity += c.intensity;
    s.max_intensity = std::max(s.max_intensity, c.intensity);
    if (c.intensity > 0.0) s.time_active_s += dt_s;
    if (c.saturated) s.time_saturated_s += dt_s;
  }
  const double n = static_cast<double>(samples.size());
  for (double& m : s.mean_abs) m /= n;
  s.mean_intensity /= n;
  s.sign_reversals_total = s.sign_reversals[0] + s.sign_reversals[1] + s.sign_reversals[2];
  return s;
}

}  // namespace pav::haptics

// The SAGAT answer's distance ladder (recordings/session/sagat.hpp), on its own until the rest of the probe's
// scoring and parsing is in sagat.cpp.
#include "recordings/session/sagat.hpp"

namespace pav::recordings {

const std::vector<double>& sagatDistanceLadder() {
  // 1-1.5-2-3-4-5-7 per decade: each step at most 1.5 times the one below, so every truth in [1, 1000] m is
  // within the scoring's 25 % of one of them.
  static const std::vector<double> ladder = {1,  1.5, 2,  3,   4,   5,   7,   10,  15,  20,  30,
                                             40, 50,  70, 100, 150, 200, 300, 400, 500, 700, 1000};
  return ladder;
}

}  // namespace pav::recordings

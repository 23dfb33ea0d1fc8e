#include "trainer/report/decimation.hpp"

#include <algorithm>
#include <cmath>

namespace pav::report {

void MinMaxDecimator::add(double t, double y) {
  if (n_ == 0) t_first_ = t;
  ++n_;
  if (std::isfinite(y)) {
    if (!any_finite_ || y < y_min_) y_min_ = y, t_min_ = t;
    if (!any_finite_ || y > y_max_) y_max_ = y, t_max_ = t;
    any_finite_ = true;
  }
  if (n_ == per_bucket_) flush();
}

void MinMaxDecimator::flush() {
  if (n_ == 0) return;
  if (!any_finite_) {
    t_.push_back(t_first_), y_.push_back(std::nan(""));
  } else if (t_min_ == t_max_) {
    t_.push_back(t_min_), y_.push_back(y_min_);
  } else if (t_min_ < t_max_) {
    t_.push_back(t_min_), y_.push_back(y_min_), t_.push_back(t_max_), y_.push_back(y_max_);
  } else {
    t_.push_back(t_max_), y_.push_back(y_max_), t_.push_back(t_min_), y_.push_back(y_min_);
  }
  n_ = 0;
  any_finite_ = false;
}

void MinMaxDecimator::finish() {
  flush();
}

std::size_t framesPerBucket(std::size_t expected_frames, std::size_t buckets) {
  if (buckets == 0) return 1;
  return std::max<std::size_t>(1, (expected_frames + buckets - 1) / buckets);
}

}  // namespace pav::report

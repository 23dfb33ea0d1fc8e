#include "avoidance/perception_params.hpp"

#include <cmath>
#include <string>

#include "core/check.hpp"

namespace pav::avoidance {
namespace {

// The value as std::to_string prints a double ("16.000000"), as these messages always have.
[[noreturn]] void bad(const std::string& field, double value, const std::string& rule) {
  core::rejectField(field, std::to_string(value), rule);
}

}  // namespace

void validate(const MatcherParams& m) {
  if (m.num_disparities < 16 || m.num_disparities % 16 != 0 || m.num_disparities > 512) {
    bad("matcher.num_disparities", m.num_disparities, "must be a multiple of 16 in [16, 512]");
  }
  if (m.min_disparity < 0 || m.min_disparity > 256)
    bad("matcher.min_disparity", m.min_disparity, "must be in [0, 256]");
  const bool bm = m.type == MatcherType::kBlockMatching;
  if (m.block_size % 2 == 0 || m.block_size < (bm ? 5 : 1) || m.block_size > (bm ? 255 : 31)) {
    bad("matcher.block_size", m.block_size,
        bm ? "must be odd, in [5, 255] for bm" : "must be odd, in [1, 31] for sgbm");
  }
  if (m.prefilter_cap < 1 || m.prefilter_cap > 63)
    bad("matcher.prefilter_cap", m.prefilter_cap, "must be in [1, 63]");
  if (m.texture_threshold < 0) bad("matcher.texture_threshold", m.texture_threshold, "must be >= 0");
  if (m.uniqueness_ratio < 0 || m.uniqueness_ratio > 100) {
    bad("matcher.uniqueness_ratio", m.uniqueness_ratio, "must be in [0, 100]");
  }
  if (m.speckle_window_size < 0) bad("matcher.speckle_window_size", m.speckle_window_size, "must be >= 0");
  if (m.speckle_range < 0) bad("matcher.speckle_range", m.speckle_range, "must be >= 0");
  if (m.p1 < 0) bad("matcher.p1", m.p1, "must be >= 0");
  if (m.p2 < 0 || (m.p2 > 0 && m.p2 <= m.p1)) bad("matcher.p2", m.p2, "must be 0 or > p1");
}

void validate(const CloudFilterParams& f) {
  if (!(std::isfinite(f.min_depth_m) && f.min_depth_m > 0.0)) bad("range[0]", f.min_depth_m, "must be > 0 m");
  if (!(std::isfinite(f.max_depth_m) && f.max_depth_m > f.min_depth_m)) {
    bad("range[1]", f.max_depth_m, "must be finite and above range[0]");
  }
  if (!(std::isfinite(f.voxel_leaf_m) && f.voxel_leaf_m >= 0.0))
    bad("voxel_leaf", f.voxel_leaf_m, "must be >= 0 m");
  if (f.pixel_stride < 1 || f.pixel_stride > 16) bad("pixel_stride", f.pixel_stride, "must be in [1, 16]");
}

}  // namespace pav::avoidance

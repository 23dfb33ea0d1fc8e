// Internal: the cloud kernel of eq 13 in float SIMD, shared by the SSE2 and
// AVX2 builds. Not part of the public API (see field.hpp).
//
// Both builds run the same eight lanes with the same IEEE operations (add,
// mul, div and sqrt are correctly rounded; no rcp/rsqrt, whose precision
// differs between CPU vendors; no FMA contraction), so they give identical
// bits and a session replays the same on a machine without AVX2.
#pragma once

#include <cstddef>

namespace pav::avoidance::detail {

struct KernelParams {
  float vx, vy, vz;  // relative velocity of the vehicle, body frame
  float mu, inv_a, half_inv_a, r_soi, gap_min, min_r2;
  float cos_h, sin_h, cos_v, sin_v;
  bool dynamic;
};

struct KernelSums {
  double sx = 0, sy = 0, sz = 0;  // sum of c_p * p
  double sv = 0;                  // sum of c_v (times v at the end)
  double closest = 0;             // nearest valid point; caller initialises to +inf
  std::size_t n_set = 0, n_beyond = 0, n_bad = 0;
};

/// Eight lanes of SSE2, two registers per value.
void cloudKernelSse2(const KernelParams& k, const float* xyz, std::size_t n_points, KernelSums& out);
/// Eight lanes of AVX2; call only when cpuHasAvx2().
void cloudKernelAvx2(const KernelParams& k, const float* xyz, std::size_t n_points, KernelSums& out);
bool cpuHasAvx2();

}  // namespace pav::avoidance::detail

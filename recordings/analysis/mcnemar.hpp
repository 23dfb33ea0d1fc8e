// McNemar's exact test for paired binary outcomes: the same encounters flown under two conditions, each
// collided or not. Only the discordant pairs carry information: b (collided under A only) and c (under B
// only).
#pragma once

#include <cstddef>

namespace pav::recordings {

/// Paired outcomes of n encounters under conditions A and B.
struct PairedBinary {
  std::size_t both = 0;     ///< collided under A and under B
  std::size_t only_a = 0;   ///< b: under A only
  std::size_t only_b = 0;   ///< c: under B only
  std::size_t neither = 0;  ///< under neither
};

/// The two-sided exact McNemar p-value: the binomial test of b successes in b + c trials at 1/2, both tails
/// (min(1, 2 P[X <= min(b, c)])); 1 where there is no discordant pair. Exact to double rounding for any n
/// (summed in log space).
double mcnemarExactP(std::size_t only_a, std::size_t only_b);

}  // namespace pav::recordings

#include "recordings/analysis/mcnemar.hpp"

#include <algorithm>
#include <cmath>

namespace pav::recordings {

double mcnemarExactP(std::size_t only_a, std::size_t only_b) {
  const std::size_t n = only_a + only_b;
  if (n == 0) return 1.0;
  const std::size_t k_max = std::min(only_a, only_b);
  const double dn = static_cast<double>(n);
  // P[X <= k_max] for X ~ Bin(n, 1/2): the terms C(n, k) 2^-n in log space, summed from the largest (k_max)
  // down, so a tail of 1e-300 and a tail near 1/2 are both exact to rounding.
  const auto log_term = [&](std::size_t k) {
    const double dk = static_cast<double>(k);
    return std::lgamma(dn + 1.0) - std::lgamma(dk + 1.0) - std::lgamma(dn - dk + 1.0) - dn * std::log(2.0);
  };
  const double top = log_term(k_max);
  double sum = 0.0;
  for (std::size_t k = 0; k <= k_max; ++k) sum += std::exp(log_term(k) - top);
  return std::min(1.0, 2.0 * std::exp(top) * sum);
}

}  // namespace pav::recordings

#include "recordings/session/tlx.hpp"

#include <stdexcept>

#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {

const std::array<std::pair<int, int>, kTlxPairs>& tlxPairs() {
  static const auto pairs = [] {
    std::array<std::pair<int, int>, kTlxPairs> p{};
    std::size_t k = 0;
    for (int i = 0; i < static_cast<int>(kTlxScales); ++i)
      for (int j = i + 1; j < static_cast<int>(kTlxScales); ++j) p[k++] = {i, j};
    return p;
  }();
  return pairs;
}

TlxWeights tlxWeights(const std::array<int, kTlxPairs>& picks) {
  TlxWeights w{};
  for (std::size_t k = 0; k < kTlxPairs; ++k) {
    const auto [a, b] = tlxPairs()[k];
    if (picks[k] != a && picks[k] != b)
      throw std::invalid_argument("pair " + std::to_string(k) + ": the pick " + std::to_string(picks[k]) +
                                  " is neither " + std::to_string(a) + " nor " + std::to_string(b));
    ++w[static_cast<std::size_t>(picks[k])];
  }
  return w;
}

double tlxRaw(const TlxRatings& r) {
  double s = 0;
  for (const int v : r) s += v;
  return s / static_cast<double>(kTlxScales);
}

double tlxWeighted(const TlxRatings& r, const TlxWeights& w) {
  double s = 0;
  for (std::size_t i = 0; i < kTlxScales; ++i) s += static_cast<double>(w[i]) * r[i];
  return s / static_cast<double>(kTlxPairs);
}

std::optional<TlxProblem> tlxProblem(const Tlx& t) {
  for (std::size_t i = 0; i < kTlxScales; ++i) {
    const int v = t.ratings[i];
    const std::string field = std::string("ratings.") + kTlxScaleKeys[i];
    if (v < 0 || v > 100) return TlxProblem{field, std::to_string(v), "must be in [0, 100]"};
    if (v % kTlxStep != 0)
      return TlxProblem{field, std::to_string(v), "must be a multiple of 5 (the scale's 21 ticks)"};
  }
  if (t.weights) {
    int sum = 0;
    for (std::size_t i = 0; i < kTlxScales; ++i) {
      const int v = (*t.weights)[i];
      if (v < 0 || v > 5)
        return TlxProblem{std::string("weights.") + kTlxScaleKeys[i], std::to_string(v),
                          "must be in [0, 5] (a subscale is in 5 of the 15 pairs)"};
      sum += v;
    }
    if (sum != static_cast<int>(kTlxPairs))
      return TlxProblem{"weights", "sum " + std::to_string(sum),
                        "must sum to 15 (one pick in each of the 15 pairs)"};
  }
  if (t.source != "window" && t.source != "model")
    return TlxProblem{"source", t.source, "must be \"window\" or \"model\""};
  return std::nullopt;
}

void checkTlx(const Tlx& t, const std::string& file, const std::string& where) {
  if (const auto p = tlxProblem(t)) throw ConfigError(file, where + "." + p->field, p->value, p->rule);
}

}  // namespace pav::recordings

// NASA-TLX (Hart & Staveland 1988), as a session stores it (docs/session-format.md, "tlx"): six subscales
// rated 0-100 in steps of 5, the raw TLX (their mean) and, when the 15 pairwise comparisons were asked, the
// weights (how often each subscale was picked as the bigger contributor: 0-5, summing to 15) and the
// weighted TLX, sum(weight * rating) / 15.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

namespace pav::recordings {

inline constexpr std::size_t kTlxScales = 6;
inline constexpr std::size_t kTlxPairs = 15;  // 6 choose 2
inline constexpr int kTlxStep = 5;

/// The subscales in the questionnaire's order: their keys in the file and the analysis (tlx_<key>).
inline constexpr std::array<const char*, kTlxScales> kTlxScaleKeys = {
    "mental", "physical", "temporal", "performance", "effort", "frustration"};
/// Their names as the questionnaire shows them, and the ends of each scale.
inline constexpr std::array<const char*, kTlxScales> kTlxScaleNames = {
    "Mental demand", "Physical demand", "Temporal demand", "Performance", "Effort", "Frustration"};
inline constexpr std::array<std::pair<const char*, const char*>, kTlxScales> kTlxScaleEnds = {{
    {"very low", "very high"},
    {"very low", "very high"},
    {"very low", "very high"},
    {"perfect", "failure"},  // performance: low is good
    {"very low", "very high"},
    {"very low", "very high"},
}};

using TlxRatings = std::array<int, kTlxScales>;
using TlxWeights = std::array<int, kTlxScales>;

struct Tlx {
  TlxRatings ratings{};               // 0..100, multiples of 5
  std::optional<TlxWeights> weights;  // the pairwise comparisons' tallies; none: raw TLX only
  std::string source = "window";      // "window" (a person answered) | "model" (a simulated participant)
};

/// The 15 pairs (i, j), i < j, in the order they are asked: (0,1), (0,2), ... (4,5).
const std::array<std::pair<int, int>, kTlxPairs>& tlxPairs();
/// The weights from the choices: picks[k] is the subscale chosen in pair k (one of its two). Throws
/// std::invalid_argument for a pick that is not in its pair.
TlxWeights tlxWeights(const std::array<int, kTlxPairs>& picks);
/// The mean of the six ratings.
double tlxRaw(const TlxRatings& ratings);
/// sum(weights * ratings) / 15.
double tlxWeighted(const TlxRatings& ratings, const TlxWeights& weights);

/// Empty when the block is valid, else the rule it breaks with the field ("ratings.effort") and value:
/// every rating in [0, 100] and a multiple of 5, every weight in [0, 5], the weights summing to 15, the
/// source "window" or "model".
struct TlxProblem {
  std::string field, value, rule;
};
std::optional<TlxProblem> tlxProblem(const Tlx& tlx);
/// tlxProblem as a ConfigError naming file and where.field (where: "tlx").
void checkTlx(const Tlx& tlx, const std::string& file, const std::string& where);

}  // namespace pav::recordings

// NASA-TLX scoring against hand-computed examples, and the session's tlx block written, added, read back and
// refused when out of range.
#include "recordings/session/tlx.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"
#include "session_files.hpp"

using namespace pav::recordings;
namespace fs = std::filesystem;

namespace {

// Ratings and the picks of a participant who ranks mental > effort > temporal > performance > frustration >
// physical: in every pair the higher-ranked one, so the weights are 5, 0, 3, 2, 4, 1.
const TlxRatings kRatings = {70, 20, 55, 35, 60, 25};
const std::array<int, kTlxScales> kRank = {0, 5, 2, 3, 1, 4};  // place in the ranking, 0 first

std::array<int, kTlxPairs> rankedPicks() {
  std::array<int, kTlxPairs> p{};
  for (std::size_t k = 0; k < kTlxPairs; ++k) {
    const auto [a, b] = tlxPairs()[k];
    p[k] = kRank[static_cast<std::size_t>(a)] < kRank[static_cast<std::size_t>(b)] ? a : b;
  }
  return p;
}

using pav::test::slurp;

fs::path tmp(const std::string& name) {
  return pav::test::scratchFolder("pav_tlx_test.") / name;
}

}  // namespace

TEST_CASE("the 15 pairs: every two subscales once, each subscale in five", "[unit]") {
  std::set<std::pair<int, int>> seen;
  std::array<int, kTlxScales> in{};
  for (const auto& [a, b] : tlxPairs()) {
    CHECK(a < b);
    seen.insert({a, b});
    ++in[static_cast<std::size_t>(a)];
    ++in[static_cast<std::size_t>(b)];
  }
  CHECK(seen.size() == 15);
  for (const int n : in) CHECK(n == 5);
}

TEST_CASE("TLX scores: raw the mean, weighted sum(w * r) / 15, hand computed", "[unit]") {
  CHECK(tlxRaw(kRatings) == Approx(265.0 / 6.0));  // 70 + 20 + 55 + 35 + 60 + 25
  const TlxWeights w = tlxWeights(rankedPicks());
  CHECK(w == TlxWeights{5, 0, 3, 2, 4, 1});
  int sum = 0;
  for (const int v : w) sum += v;
  CHECK(sum == 15);
  // 5*70 + 0*20 + 3*55 + 2*35 + 4*60 + 1*25 = 850
  CHECK(tlxWeighted(kRatings, w) == Approx(850.0 / 15.0));
  // Equal weights 2.5 each are impossible, but uniform ratings give the rating whatever the weights.
  CHECK(tlxWeighted({40, 40, 40, 40, 40, 40}, w) == Approx(40.0));
  auto bad = rankedPicks();
  bad[0] = 3;  // pair (0, 1): 3 is in neither
  CHECK_THROWS_AS(tlxWeights(bad), std::invalid_argument);
}

TEST_CASE("a TLX block out of range or off the scale's ticks names its field and value", "[unit]") {
  Tlx t;
  t.ratings = kRatings;
  CHECK_FALSE(tlxProblem(t));
  t.ratings[4] = 52;
  REQUIRE(tlxProblem(t));
  CHECK(tlxProblem(t)->field == "ratings.effort");
  CHECK(tlxProblem(t)->value == "52");
  t.ratings[4] = 105;
  CHECK(tlxProblem(t)->rule == "must be in [0, 100]");
  t.ratings = kRatings;
  t.weights = TlxWeights{5, 0, 3, 2, 4, 0};
  CHECK(tlxProblem(t)->field == "weights");
  t.weights = TlxWeights{6, 0, 3, 2, 4, 0};
  CHECK(tlxProblem(t)->field == "weights.mental");
  CHECK_THROWS_WITH(checkTlx(t, "s.json", "tlx"), Catch::StartsWith("s.json: tlx.weights.mental = 6: "));
}

TEST_CASE("the session's tlx block: added after the flight as the writer writes it, read back, checked",
          "[unit]") {
  Session s = pav::test::oneFrameSession();
  Tlx t;
  t.ratings = kRatings;
  t.weights = tlxWeights(rankedPicks());
  const auto plain = tmp("plain.json"), with = tmp("with.json");
  writeSession(s, plain.string());
  addTlxToSession(plain.string(), t);
  s.tlx = t;
  writeSession(s, with.string());
  CHECK(slurp(plain) == slurp(with));  // the same bytes either way
  CHECK_THROWS_WITH(addTlxToSession(plain.string(), t), Catch::Contains("already holds a tlx block"));
  const Session back = readSessionRecords(with.string());
  REQUIRE(back.tlx);
  CHECK(back.tlx->ratings == kRatings);
  CHECK(back.tlx->weights == t.weights);
  CHECK(back.tlx->source == "window");
  // Off the scale, off a tick, or scores that are not the answers': the file, field and value named.
  const std::string text = slurp(with);
  const auto edited = [&](const std::string& from, const std::string& to) {
    return pav::test::readErrorOfEdit(text, from, to, tmp("edited.json"));
  };
  const std::string p = tmp("edited.json").string();
  CHECK(edited("\"effort\":60", "\"effort\":62") ==
        p + ": tlx.ratings.effort = 62: must be a multiple of 5 (the scale's 21 ticks)");
  CHECK(edited("\"effort\":60", "\"effort\":60.5") ==
        p + ": tlx.ratings.effort = 60.5: must be a whole number (the scale's ticks are 0, 5, .. 100)");
  CHECK(edited("\"mental\":70", "\"mental\":110") == p + ": tlx.ratings.mental = 110: must be in [0, 100]");
  CHECK_THAT(edited("\"mental\":5,", "\"mental\":4,"), Catch::StartsWith(p + ": tlx.weights = sum 14: "));
  CHECK_THAT(edited("\"raw\":", "\"raw\":1"), Catch::StartsWith(p + ": tlx.raw = "));
}

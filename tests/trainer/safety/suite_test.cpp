// The suite's paired collision table against counts made by hand.
#include "trainer/safety/suite.hpp"

#include <catch2/catch.hpp>

using namespace pav;

TEST_CASE("pairedCollisions: discordant encounters counted per pair of conditions, McNemar's p from them",
          "[unit]") {
  const std::vector<safety::Condition> conds = safety::conditions("both", false);  // off, paper, improved
  REQUIRE(conds.size() == 3);
  // Six encounters of two families; collided under (off, paper, improved):
  const int hit[6][3] = {{1, 1, 0}, {1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 1, 1}, {0, 0, 0}};
  std::vector<safety::RunResult> results;
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t c = 0; c < 3; ++c) {
      safety::RunResult r;
      r.index = i;
      r.condition = c;
      r.family = i < 3 ? 0 : 1;
      r.collisions = hit[i][c] * 2;  // episodes: any > 0 is collided
      results.push_back(r);
    }
  results.erase(results.begin() + 17);  // encounter 5 not flown under improved: not paired for it
  const auto paired = safety::pairedCollisions(results, conds);
  const auto find = [&](const std::string& fam, const std::string& a, const std::string& b) {
    for (const auto& p : paired)
      if (p.family == fam && p.a == a && p.b == b) return p;
    FAIL("no row " << fam << " " << a << " " << b);
    return safety::PairedCollisions{};
  };
  const auto all_op = find("all", "off", "paper");
  CHECK(all_op.counts.both == 2);
  CHECK(all_op.counts.only_a == 2);
  CHECK(all_op.counts.only_b == 0);
  CHECK(all_op.counts.neither == 2);
  CHECK(all_op.p == Approx(0.5));  // 2 * 2^-2
  const auto all_oi = find("all", "off", "improved");
  CHECK(all_oi.counts.both == 1);
  CHECK(all_oi.counts.only_a == 3);
  CHECK(all_oi.counts.only_b == 1);
  CHECK(all_oi.counts.neither == 0);  // encounter 5 left out
  CHECK(all_oi.p == Approx(0.625));   // 2 P[X <= 1], X ~ Bin(4, 1/2): 2 (1 + 4) / 16
  const auto fam0 = find(safety::familyName(static_cast<safety::Family>(0)), "paper", "improved");
  CHECK(fam0.counts.only_a == 1);
  CHECK(fam0.counts.only_b == 0);
  CHECK(fam0.counts.neither == 2);
  // Rows: every pair of the 3 conditions, for each family and "all".
  CHECK(paired.size() == 3 * (safety::kFamilyCount + 1));
  const std::string text = safety::pairedTableText(paired);
  CHECK_THAT(text, Catch::Contains("McNemar"));
  CHECK_THAT(text, Catch::Contains("off                paper"));
}

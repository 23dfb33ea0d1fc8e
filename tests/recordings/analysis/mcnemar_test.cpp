// McNemar's exact p against R's binom.test (Rscript: the test fails where R is missing), and its edge cases.
#include "recordings/analysis/mcnemar.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <utility>
#include <vector>

using pav::recordings::mcnemarExactP;

TEST_CASE("mcnemarExactP: the edge cases by hand", "[unit]") {
  CHECK(mcnemarExactP(0, 0) == 1.0);
  CHECK(mcnemarExactP(3, 3) == 1.0);
  CHECK(mcnemarExactP(0, 1) == 1.0);               // 2 * 1/2
  CHECK(mcnemarExactP(0, 5) == Approx(2.0 / 32));  // 2 * 2^-5
  CHECK(mcnemarExactP(5, 0) == mcnemarExactP(0, 5));
  CHECK(mcnemarExactP(1, 9) == Approx(2.0 * 11.0 / 1024.0));       // 2 (C(10,0) + C(10,1)) 2^-10
  CHECK(mcnemarExactP(0, 1000) == Approx(std::ldexp(1.0, -999)));  // 1.9e-301: no underflow on the way
  CHECK(mcnemarExactP(400, 600) == Approx(mcnemarExactP(600, 400)));
}

TEST_CASE("mcnemarExactP equals R's binom.test(b, b + c, 1/2) two-sided", "[functional]") {
  std::mt19937 rng(3);
  std::vector<std::pair<std::size_t, std::size_t>> cases = {{1, 2}, {10, 3}, {40, 60}, {250, 310}, {0, 12}};
  for (int i = 0; i < 60; ++i) cases.emplace_back(rng() % 80, rng() % 80);
  const auto dir = std::filesystem::temp_directory_path() / "pav_mcnemar";
  std::filesystem::create_directories(dir);
  {
    std::ofstream r(dir / "p.R");
    r << "x <- c(";
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto [b, c] = cases[i];
      r << (i ? ", " : "") << "if (" << b + c << " == 0) 1 else binom.test(" << b << ", " << b + c
        << ", 0.5)$p.value";
    }
    r << ")\nwriteLines(sprintf('%.17g', x), " << '"' << (dir / "p.txt").string() << "\")\n";
  }
  REQUIRE(std::system(("Rscript '" + (dir / "p.R").string() + "'").c_str()) == 0);
  std::ifstream in(dir / "p.txt");
  for (const auto& [b, c] : cases) {
    double expected = 0.0;
    REQUIRE(in >> expected);
    INFO("b " << b << ", c " << c);
    CHECK(mcnemarExactP(b, c) == Approx(expected).epsilon(1e-10));
  }
}

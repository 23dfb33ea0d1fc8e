// The sweep's grid against brute force: every combination of the axes' values exactly once, the first axis
// slowest; the --set parser's refusals; the labels name only what varies.
#include "trainer/study/sweep.hpp"

#include <catch2/catch.hpp>
#include <set>
#include <string>
#include <vector>

#include "recordings/scenario/config_error.hpp"

using pav::study::SweepAxis;

TEST_CASE("sweep grid: the cartesian product of the axes, first axis slowest", "[unit]") {
  const std::vector<SweepAxis> axes = {{"a", {"1", "2", "3"}}, {"b", {"x"}}, {"c", {"p", "q"}}};
  const auto grid = pav::study::sweepGrid(axes);
  std::vector<std::vector<std::string>> brute;
  for (const auto& a : axes[0].values)
    for (const auto& b : axes[1].values)
      for (const auto& c : axes[2].values) brute.push_back({"a=" + a, "b=" + b, "c=" + c});
  CHECK(grid == brute);
  CHECK(std::set<std::vector<std::string>>(grid.begin(), grid.end()).size() == 6);
  CHECK(pav::study::sweepLabel(axes, grid[1]) == "a=1, c=q");  // b has one value: not what differs
  CHECK(pav::study::sweepLabel({{"b", {"x"}}}, {"b=x"}) == "b=x");
  CHECK(pav::study::sweepGrid({}).size() == 1);
}

TEST_CASE("sweep --set: KEY=V1,V2,... read, empty lists and values refused", "[unit]") {
  const auto axis = pav::study::parseSweepAxis("field.mu=10,20,40");
  CHECK(axis.key == "field.mu");
  CHECK(axis.values == std::vector<std::string>{"10", "20", "40"});
  CHECK(pav::study::parseSweepAxis("assist.mode=improved").values == std::vector<std::string>{"improved"});
  for (const char* bad : {"field.mu", "=1,2", "field.mu=", "field.mu=1,", "field.mu=,1", "field.mu=1,,2"}) {
    INFO(bad);
    CHECK_THROWS_AS(pav::study::parseSweepAxis(bad), pav::recordings::ConfigError);
    try {
      pav::study::parseSweepAxis(bad);
    } catch (const pav::recordings::ConfigError& e) {
      CHECK(std::string(e.what()).find("--set") != std::string::npos);
    }
  }
}

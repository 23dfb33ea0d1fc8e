// The improved assist's obstacle memory: which cells it keeps (the map's hash and floor decide where a cell
// is found, never which cells there are).
#include "avoidance/improved.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <vector>

namespace {

using namespace pav::avoidance;

ImprovedAssist makeAssist() {
  return ImprovedAssist(FieldParams{}, ConverterParams{}, ImprovedParams{}, 0.165, 2.0 * 9.81);
}

std::size_t remembered(ImprovedAssist& a, const std::vector<Eigen::Vector3f>& pts, double t,
                       bool valid = true) {
  a.update(pts, {}, valid, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
           t);
  return a.memorySize();
}

}  // namespace

TEST_CASE("memory cells are floor(p / cell): either side of zero are two cells", "[unit]") {
  // floor(-0.5) = floor(-0.1) = -1, floor(0.1) = floor(0.5) = 0 (cells of 0.1 m): two cells. Truncation
  // toward zero would put all four in cell 0.
  ImprovedAssist a = makeAssist();
  const std::vector<Eigen::Vector3f> pts = {
      {-0.05f, 3.0f, 0.05f}, {-0.01f, 3.0f, 0.05f}, {0.01f, 3.0f, 0.05f}, {0.05f, 3.0f, 0.05f}};
  CHECK(remembered(a, pts, 0.0) == 2);
  const std::vector<Eigen::Vector3f> neg = {{-0.15f, 3.0f, 0.05f}, {-0.11f, 3.0f, 0.05f}};
  ImprovedAssist b = makeAssist();
  CHECK(remembered(b, neg, 0.0) == 1);  // floor(-1.5) = floor(-1.1) = -2
}

TEST_CASE("a long wall along x keeps one cell per patch, tick after tick", "[unit]") {
  // 1500 cells that differ only in x (the case the old hash put in one slot): each stored once, found again
  // the next tick (no duplicates), none dropped.
  ImprovedAssist a = makeAssist();
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 1500; ++i)
    wall.emplace_back(-75.0f + 0.1f * static_cast<float>(i) + 0.05f, 1.55f, 0.55f);
  CHECK(remembered(a, wall, 0.0) == 1500);
  CHECK(remembered(a, wall, 0.005) == 1500);
  CHECK(a.last().n_dropped == 0);
}

TEST_CASE("with omni a cell not seen is dropped, and the memory serves when the sensor delivers nothing",
          "[unit]") {
  ImprovedAssist a = makeAssist();
  const std::vector<Eigen::Vector3f> two = {{2.05f, 0.05f, 0.05f}, {-2.05f, 0.05f, 0.05f}};
  CHECK(remembered(a, two, 0.0) == 2);
  const std::vector<Eigen::Vector3f> one = {{2.05f, 0.05f, 0.05f}};
  CHECK(remembered(a, one, 0.005) == 1);  // every direction in view: the other is gone
  CHECK(a.last().n_memory == 0);
  CHECK(remembered(a, {}, 0.010, false) == 1);  // no data: the remembered point enters the field
  CHECK(a.last().n_memory == 1);
  CHECK(a.last().nearest_m == Approx(std::sqrt(2.05 * 2.05 + 2 * 0.05 * 0.05)).epsilon(1e-6));
}

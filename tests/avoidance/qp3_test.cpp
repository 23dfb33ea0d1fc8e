// The safety filter's QP (avoidance/qp3.hpp): Goldfarb-Idnani's active set against enumeration of every
// active set of at most three constraints, over random, degenerate and infeasible programmes.
#include "avoidance/qp3.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace {

using pav::avoidance::solveQp3;
using pav::avoidance::solveQp3BruteForce;

Eigen::Vector3d unit(pav::core::Rng& rng) {
  Eigen::Vector3d v;
  do {
    v = {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
  } while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}

}  // namespace

TEST_CASE("qp3: no violated constraint leaves the reference exactly", "[unit]") {
  const std::vector<Eigen::Vector3d> n{{1, 0, 0}, {0, 1, 0}};
  const std::vector<double> s{1.0, 2.0};
  const Eigen::Vector3d a(0.5, -3.0, 7.0);
  const auto r = solveQp3(a, n, s);
  CHECK(r.feasible);
  CHECK(r.n_active == 0);
  CHECK(r.a == a);  // bit for bit
}

TEST_CASE("qp3: a corner, by hand: both faces active, the free axis kept", "[unit]") {
  // x <= 1 and y <= 1 from (3, 2, 5): the nearest point is (1, 1, 5).
  const std::vector<Eigen::Vector3d> n{{1, 0, 0}, {0, 1, 0}};
  const std::vector<double> s{1.0, 1.0};
  const auto r = solveQp3({3.0, 2.0, 5.0}, n, s);
  REQUIRE(r.feasible);
  CHECK(r.n_active == 2);
  CHECK((r.a - Eigen::Vector3d(1.0, 1.0, 5.0)).norm() < 1e-12);
  // A face at 45 deg to both: only it binds when the reference lies past it only.
  const std::vector<Eigen::Vector3d> n2{Eigen::Vector3d(1, 1, 0).normalized()};
  const auto r2 = solveQp3({2.0, 0.0, 0.0}, n2, std::vector<double>{0.0});
  CHECK((r2.a - Eigen::Vector3d(1.0, -1.0, 0.0)).norm() < 1e-12);
}

TEST_CASE("qp3: random programmes agree with enumeration of every active set", "[unit]") {
  pav::core::Rng rng(2301);
  int infeasible = 0, active3 = 0, degenerate = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int m = 1 + static_cast<int>(rng.uniform() * 9.0);
    std::vector<Eigen::Vector3d> n;
    std::vector<double> s;
    for (int i = 0; i < m; ++i) {
      // A third of the programmes repeat or nearly repeat a normal (a face's neighbouring samples), or add
      // one in the span of two others (a dependent set).
      if (i > 0 && rng.uniform() < 0.15) {
        n.push_back((n[static_cast<std::size_t>(i - 1)] + 1e-7 * unit(rng)).normalized());
        ++degenerate;
      } else if (i > 1 && rng.uniform() < 0.1) {
        n.push_back((n[0] + n[1]).normalized());
        ++degenerate;
      } else {
        n.push_back(unit(rng));
      }
      s.push_back(rng.uniform(-5.0, 5.0));
    }
    const Eigen::Vector3d a(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
    const auto fast = solveQp3(a, n, s, 1e-9);
    const auto slow = solveQp3BruteForce(a, n, s, 1e-7);
    INFO("trial " << trial << " m " << m);
    if (!slow.feasible) {
      // Enumeration finds no vertex: the set may still be feasible and unbounded in a direction only when it
      // has a feasible point; a polyhedron in R^3 with a point has a nearest point on a face of <= 3 rows, so
      // enumeration is exact here.
      CHECK_FALSE(fast.feasible);
      ++infeasible;
      continue;
    }
    REQUIRE(fast.feasible);
    CHECK((fast.a - slow.a).norm() < 1e-6 * (1.0 + slow.a.norm()));
    for (int i = 0; i < m; ++i)
      CHECK(n[static_cast<std::size_t>(i)].dot(fast.a) <= s[static_cast<std::size_t>(i)] + 1e-7);
    active3 += fast.n_active == 3;
  }
  CHECK(infeasible > 20);  // the sample reaches every branch
  CHECK(active3 > 100);
  CHECK(degenerate > 500);
}

TEST_CASE("qp3: opposite walls closer than the bounds allow are infeasible, non-finite input too", "[unit]") {
  const std::vector<Eigen::Vector3d> n{{1, 0, 0}, {-1, 0, 0}};
  CHECK_FALSE(solveQp3({0, 0, 0}, n, std::vector<double>{-1.0, -1.0}).feasible);
  CHECK(solveQp3({0, 0, 0}, n, std::vector<double>{1.0, -0.5}).feasible);
  CHECK_FALSE(solveQp3({NAN, 0, 0}, n, std::vector<double>{1.0, 1.0}).feasible);
  const std::vector<Eigen::Vector3d> bad{{INFINITY, 0, 0}};
  CHECK_FALSE(solveQp3({0, 0, 0}, bad, std::vector<double>{1.0}).feasible);
}

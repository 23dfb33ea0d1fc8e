// The safety filter's quadratic programme: the point of a polyhedron in R^3 nearest to a reference,
//   min |a - a_ref|^2  subject to  n_i . a <= s_i  (i = 0 .. m-1),
// solved exactly by the dual active-set method of Goldfarb & Idnani (Math. Programming 27, 1983) with the
// identity as the Hessian: it starts at the unconstrained minimum a_ref, adds the most violated constraint,
// and steps so that the multipliers stay non-negative, dropping a constraint when one would turn negative.
// In three variables at most three constraints are active; the method ends in finitely many steps, with
// an infeasible set detected. Pure Eigen and std, no allocation (m is given as spans over caller storage).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>

namespace pav::avoidance {

struct Qp3Result {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // the minimiser (a_ref when nothing is violated)
  bool feasible = true;                         // false: no point satisfies every constraint
  int n_active = 0;                             // constraints active at the solution (0-3)
  std::array<std::size_t, 3> active{0, 0, 0};   // their indices, the first n_active
  std::array<double, 3> multiplier{0.0, 0.0, 0.0};
  int iterations = 0;  // constraints added or dropped
};

/// Solves the programme above. normals: unit (or any non-zero) vectors; bounds: s_i; tol: a constraint with
/// n . a - s <= tol counts as met. Never throws; non-finite input gives feasible = false.
Qp3Result solveQp3(const Eigen::Vector3d& a_ref, std::span<const Eigen::Vector3d> normals,
                   std::span<const double> bounds, double tol = 1e-9);

/// The same by enumeration (every subset of at most three constraints made active, the feasible candidate
/// nearest a_ref): the oracle of the tests, O(m^4). Same contract.
Qp3Result solveQp3BruteForce(const Eigen::Vector3d& a_ref, std::span<const Eigen::Vector3d> normals,
                             std::span<const double> bounds, double tol = 1e-9);

}  // namespace pav::avoidance

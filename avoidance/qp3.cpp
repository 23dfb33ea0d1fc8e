#include "avoidance/qp3.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace pav::avoidance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxIterations = 200;  // adds and drops; Goldfarb-Idnani ends far sooner in three variables

bool finiteInput(const Eigen::Vector3d& a_ref, std::span<const Eigen::Vector3d> normals,
                 std::span<const double> bounds) {
  if (!a_ref.allFinite() || normals.size() != bounds.size()) return false;
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (!normals[i].allFinite() || !std::isfinite(bounds[i]) || normals[i].squaredNorm() == 0.0) return false;
  return true;
}

}  // namespace

Qp3Result solveQp3(const Eigen::Vector3d& a_ref, std::span<const Eigen::Vector3d> normals,
                   std::span<const double> bounds, double tol) {
  Qp3Result out;
  out.a = a_ref;
  if (!finiteInput(a_ref, normals, bounds)) {
    out.feasible = false;
    return out;
  }
  // In Goldfarb-Idnani's form c . x >= e: c = -n, e = -s; the slack of i at x is s_i - n_i . x.
  Eigen::Vector3d& x = out.a;
  std::array<std::size_t, 3> act{};
  std::array<double, 3> u{};
  int q = 0;
  const auto slack = [&](std::size_t i) { return bounds[i] - normals[i].dot(x); };
  const auto drop = [&](int k) {
    for (int j = k; j + 1 < q; ++j) act[j] = act[j + 1], u[j] = u[j + 1];
    --q;
  };
  while (out.iterations < kMaxIterations) {
    // The most violated constraint not active.
    std::size_t p = normals.size();
    double worst = -tol;
    for (std::size_t i = 0; i < normals.size(); ++i) {
      const double sl = slack(i) / normals[i].norm();
      if (sl < worst) {
        bool active = false;
        for (int j = 0; j < q; ++j) active = active || act[j] == i;
        if (!active) worst = sl, p = i;
      }
    }
    if (p == normals.size()) break;  // all met: optimal (the multipliers stayed non-negative)
    const Eigen::Vector3d c_p = -normals[p];
    double slack_p = slack(p), u_p = 0.0;
    for (;;) {
      ++out.iterations;
      if (out.iterations > kMaxIterations) break;
      // z: the step in x that raises c_p . x and keeps the active constraints; r: their multipliers' rate.
      Eigen::Vector3d z = c_p;
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      if (q > 0) {
        Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> N(3, q);
        for (int j = 0; j < q; ++j) N.col(j) = -normals[act[j]];
        const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> G = N.transpose() * N;
        const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> rq = G.ldlt().solve(N.transpose() * c_p);
        for (int j = 0; j < q; ++j) r[j] = rq[j];
        z = c_p - N * rq;
      }
      const double zz = z.squaredNorm();
      const double t2 = zz > 1e-12 * c_p.squaredNorm() ? -slack_p / zz : kInf;
      double t1 = kInf;
      int k = -1;
      for (int j = 0; j < q; ++j) {
        if (r[j] > 1e-12 && u[j] / r[j] < t1) t1 = u[j] / r[j], k = j;
      }
      if (t1 == kInf && t2 == kInf) {
        out.feasible = false;  // c_p is a non-negative combination of the active ones: nothing satisfies all
        return out;
      }
      const double t = std::min(t1, t2);
      if (t2 != kInf) {
        x += t * z;
        slack_p += t * zz;
      }
      for (int j = 0; j < q; ++j) u[j] -= t * r[j];
      u_p += t;
      if (t2 <= t1) {  // a full step: p is met with equality and joins the active set
        act[q] = p;
        u[q] = u_p;
        ++q;
        break;
      }
      drop(k);  // a partial step: k's multiplier reached zero
    }
  }
  if (out.iterations > kMaxIterations) out.feasible = false;
  out.n_active = q;
  for (int j = 0; j < q; ++j) out.active[j] = act[j], out.multiplier[j] = u[j];
  return out;
}

Qp3Result solveQp3BruteForce(const Eigen::Vector3d& a_ref, std::span<const Eigen::Vector3d> normals,
                             std::span<const double> bounds, double tol) {
  Qp3Result best;
  best.a = a_ref;
  best.feasible = false;
  if (!finiteInput(a_ref, normals, bounds)) return best;
  const std::size_t m = normals.size();
  double best_d = kInf;
  const auto consider = [&](const std::size_t* idx, int q) {
    Eigen::Vector3d a = a_ref;
    if (q > 0) {
      Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> N(3, q);
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> s(q);
      for (int j = 0; j < q; ++j) N.col(j) = normals[idx[j]], s[j] = bounds[idx[j]];
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> G = N.transpose() * N;
      Eigen::FullPivLU<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>> lu(G);
      if (lu.rank() < q) return;  // dependent normals: a smaller subset gives the same affine set
      a = a_ref - N * lu.solve(N.transpose() * a_ref - s);
    }
    for (std::size_t i = 0; i < m; ++i)
      if (normals[i].dot(a) - bounds[i] > tol * normals[i].norm()) return;
    const double d = (a - a_ref).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best.a = a;
      best.feasible = true;
      best.n_active = q;
      for (int j = 0; j < q; ++j) best.active[j] = idx[j];
    }
  };
  consider(nullptr, 0);
  for (std::size_t i = 0; i < m; ++i) {
    std::size_t idx[3] = {i, 0, 0};
    consider(idx, 1);
    for (std::size_t j = i + 1; j < m; ++j) {
      idx[1] = j;
      consider(idx, 2);
      for (std::size_t k = j + 1; k < m; ++k) {
        idx[2] = k;
        consider(idx, 3);
      }
    }
  }
  return best;
}

}  // namespace pav::avoidance

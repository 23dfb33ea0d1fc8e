#include "avoidance/field.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "avoidance/field_kernel.hpp"
#include "core/check.hpp"
#include "core/units.hpp"

namespace pav::avoidance {
namespace {

using core::kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Points closer than this to the vehicle's origin have no usable direction: skipped like NaN.
constexpr double kMinRange_m = 1e-6;

PointField evaluate(const FieldParams& params, const Frustum& fov, const Eigen::Vector3d& p_BP_B,
                    const Eigen::Vector3d& v_rel_B) {
  PointField out;
  out.r_m = p_BP_B.norm();
  if (!p_BP_B.allFinite() || !v_rel_B.allFinite() || !(out.r_m > kMinRange_m)) {
    out = PointField{};
    out.finite_input = false;
    return out;
  }
  const Eigen::Vector3d n = p_BP_B / out.r_m;  // eq 7: from the vehicle toward the point
  out.in_fov = fov.contains(p_BP_B);
  const double r = out.r_m;
  const double mu = params.mu;

  if (params.mode == FieldMode::kStatic) {
    out.in_set = out.in_fov && r < params.r_soi_m;
    if (!out.in_set) return out;
    out.potential = mu * (1.0 / r - 1.0 / params.r_soi_m);
    const double rc = std::max(r, params.min_gap_m);
    out.force_B = -mu / (rc * rc) * n;
    return out;
  }

  const double v_vo = v_rel_B.dot(n);  // eq 1
  out.v_vo_mps = v_vo;
  const double a = params.a_max_mps2;
  const double v_app = std::max(v_vo, 0.0);
  const double r_brake = v_app * v_app / (2.0 * a);  // eq 2
  const double gap = r - r_brake;
  out.in_set = out.in_fov && gap < params.r_soi_m;
  if (!out.in_set || v_vo <= 0.0)
    return out;  // eq 3, first branch: receding points are in U but push nothing

  out.beyond_braking = gap <= 0.0;
  out.potential = out.beyond_braking ? kInf : mu * (1.0 / gap - 1.0 / params.r_soi_m);
  const double g = std::max(gap, params.min_gap_m);
  const double w = mu / (g * g);
  const Eigen::Vector3d f1 = -w * (1.0 + v_vo / a) * n;                  // eq 11
  const Eigen::Vector3d f2 = w * v_vo / (r * a) * (v_rel_B - v_vo * n);  // eq 12
  out.force_B = f1 + f2;
  return out;
}

void accumulate(CloudField& acc, const PointField& pf) {
  if (!pf.finite_input) {
    ++acc.n_nonfinite;
    return;
  }
  acc.closest_m = std::min(acc.closest_m, pf.r_m);
  if (!pf.in_set) return;
  ++acc.n_in_set;
  acc.n_beyond_braking += pf.beyond_braking ? 1 : 0;
  acc.force_sum_B += pf.force_B;
}

CloudField allSkipped(std::size_t n_points) {
  CloudField acc;
  acc.closest_m = kInf;
  acc.n_points = acc.n_nonfinite = n_points;
  return acc;
}

void finish(CloudField& acc) {
  acc.force_total_B = acc.n_in_set > 0 ? Eigen::Vector3d(acc.force_sum_B / static_cast<double>(acc.n_in_set))
                                       : Eigen::Vector3d::Zero();
}

}  // namespace

double fovHalfCos(double fov_deg) {
  return fov_deg >= 360.0 ? -1.0 : std::cos(fov_deg * kPi / 360.0);
}
double fovHalfSin(double fov_deg) {
  return fov_deg >= 360.0 ? 0.0 : std::sin(fov_deg * kPi / 360.0);
}

void validate(const FieldParams& p) {
  const RangeCheck ranges("field");
  visitParams(p, ranges);
  core::checkField(p.mu <= std::numeric_limits<float>::max(), "field.mu", p.mu,
                   "must fit the float kernel (at most FLT_MAX)");
  if (const double floor = minGapFloor_m(p.mu); !(p.min_gap_m >= floor)) {
    std::ostringstream rule;
    rule.precision(3);
    rule << "must be at least " << floor << " m for mu = " << p.mu
         << " (sqrt(mu / sqrt(FLT_MAX)): below it the float kernel's force overflows)";
    core::rejectField("field.min_gap", p.min_gap_m, rule.str());
  }
}

double minGapFloor_m(double mu) {
  return std::sqrt(mu / std::sqrt(static_cast<double>(std::numeric_limits<float>::max())));
}

PointField pointField(const FieldParams& params, const Eigen::Vector3d& p_BP_B, const Eigen::Vector3d& v_WB_B,
                      const Eigen::Vector3d& v_WP_B) {
  return evaluate(params, Frustum(params), p_BP_B, v_WB_B - v_WP_B);
}

CloudField aggregate(std::span<const PointField> points) {
  CloudField acc;
  acc.closest_m = kInf;
  acc.n_points = points.size();
  for (const auto& pf : points) accumulate(acc, pf);
  finish(acc);
  return acc;
}

CloudField cloudFieldReference(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                               const Eigen::Vector3d& v_WB_B, std::span<const Eigen::Vector3f> v_WP_B) {
  const Frustum fov(params);
  CloudField acc;
  acc.closest_m = kInf;
  acc.n_points = p_BP_B.size();
  // A point farther than r_soi plus the braking distance of the whole relative speed is outside U whatever
  // its bearing (|v_vo| <= |v_rel|), so it only counts for the closest range: evaluate() would find the same
  // r and no more. The bound is padded well past rounding; NaN and infinity fail it and take the full path.
  const bool dynamic = params.mode == FieldMode::kDynamic;
  const double inv_2a = 0.5 / params.a_max_mps2;
  for (std::size_t i = 0; i < p_BP_B.size(); ++i) {
    const Eigen::Vector3d v_rel =
        v_WP_B.empty() ? v_WB_B : Eigen::Vector3d(v_WB_B - v_WP_B[i].cast<double>());
    const Eigen::Vector3d p = p_BP_B[i].cast<double>();
    const double r = p.norm();
    const double reach = dynamic ? params.r_soi_m + 1.001 * v_rel.squaredNorm() * inv_2a : params.r_soi_m;
    if (std::isfinite(r) && r >= (1.0 + 1e-9) * reach + 1e-9) {  // false for a NaN reach
      acc.closest_m = std::min(acc.closest_m, r);
      continue;
    }
    accumulate(acc, evaluate(params, fov, p, v_rel));
  }
  finish(acc);
  return acc;
}

CloudField cloudField(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                      const Eigen::Vector3d& v_WB_B) {
  // Without a velocity no point can be judged.
  if (!v_WB_B.allFinite()) return allSkipped(p_BP_B.size());
#if defined(__x86_64__) || defined(__i386__)
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed xyz floats");
  const Frustum fov(params);
  const auto f = [](double d) { return static_cast<float>(d); };
  const detail::KernelParams k{f(v_WB_B.x()),
                               f(v_WB_B.y()),
                               f(v_WB_B.z()),
                               f(params.mu),
                               f(1.0 / params.a_max_mps2),
                               f(0.5 / params.a_max_mps2),
                               f(params.r_soi_m),
                               f(params.min_gap_m),
                               f(kMinRange_m * kMinRange_m),
                               f(fov.cos_h),
                               f(fov.sin_h),
                               f(fov.cos_v),
                               f(fov.sin_v),
                               params.mode == FieldMode::kDynamic};
  detail::KernelSums sums;
  sums.closest = kInf;
  const float* xyz = p_BP_B.empty() ? nullptr : p_BP_B.data()->data();
  if (detail::cpuHasAvx2()) {
    detail::cloudKernelAvx2(k, xyz, p_BP_B.size(), sums);
  } else {
    detail::cloudKernelSse2(k, xyz, p_BP_B.size(), sums);
  }
  CloudField acc;
  acc.n_points = p_BP_B.size();
  acc.n_in_set = sums.n_set;
  acc.n_beyond_braking = sums.n_beyond;
  acc.n_nonfinite = sums.n_bad;
  acc.closest_m = sums.closest;
  // The common component along v is applied once, in the same float v the kernel used.
  acc.force_sum_B =
      Eigen::Vector3d(sums.sx, sums.sy, sums.sz) + sums.sv * v_WB_B.cast<float>().cast<double>();
  finish(acc);
  return acc;
#else
  return cloudFieldReference(params, p_BP_B, v_WB_B);
#endif
}

CloudField cloudField(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                      const Eigen::Vector3d& v_WB_B, std::span<const Eigen::Vector3f> v_WP_B) {
  assert(v_WP_B.size() == p_BP_B.size());
  if (v_WP_B.size() != p_BP_B.size()) {
    return allSkipped(p_BP_B.size());  // never throw in the tick: a mismatched cloud is no data
  }
  // Moving obstacles are the rare case: the double-precision per-point path serves them.
  return cloudFieldReference(params, p_BP_B, v_WB_B, v_WP_B);
}

}  // namespace pav::avoidance

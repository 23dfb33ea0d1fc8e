// The dynamic potential and force field of Rehmatullah & Kelly (eqs 1-13).
//
// Pure Eigen and std: no I/O, no clock, no allocation in the per-tick calls.
// Frames: everything is in the vehicle's body frame B (FLU). A point P of the
// cloud is given as p_BP_B, its position relative to the vehicle; the
// vehicle's velocity relative to the world as v_WB_B; an obstacle point's own
// velocity as v_WP_B (zero for a static world).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>

#include "avoidance/param_info.hpp"

namespace pav::avoidance {

/// How the field treats relative velocity.
enum class FieldMode {
  kDynamic,  // eq 3: r_m from the approach speed, receding points give nothing
  kStatic,   // the paper's experiments: U = mu (1/r - 1/r_soi), distance only
};

/// Field parameters. Defaults: the paper's simulation (Section V-A).
struct FieldParams {
  double mu = 20.0;          // constant of proportionality
  double a_max_mps2 = 5.0;   // maximum deceleration, eq 2
  double r_soi_m = 5.0;      // sphere of influence radius
  double fov_h_deg = 98.0;   // horizontal FOV about body +x (VI-Sensor)
  double fov_v_deg = 72.56;  // vertical FOV: the VI-Sensor's 752x480 at 98 deg horizontal
  FieldMode mode = FieldMode::kDynamic;
  // r - r_m is clamped to at least this while approaching, so a point inside
  // its braking distance (eq 3's infinite branch) keeps a finite force with
  // the right direction; the converter saturates it. At least minGapFloor_m(mu).
  double min_gap_m = 1e-3;
};

/// cos and sin of half a field of view [deg] (>= 360: every direction, cos -1 and sin 0): eq 4's frustum test
/// is cos_h |y| <= sin_h x and cos_v |z| <= sin_v x.
double fovHalfCos(double fov_deg);
double fovHalfSin(double fov_deg);

/// Eq 4's frustum about body +x: the bearing of (x, |y|) from +x in the x-y plane is at most half the
/// horizontal FOV, and the same for (x, |z|) in the x-z plane. cos(a)|y| <= sin(a) x holds exactly when that
/// angle is at most a, for any a in [0, pi]: no atan2 per point. The field, the improved assist and the
/// safety filter test one.
struct Frustum {
  double cos_h, sin_h, cos_v, sin_v;
  explicit Frustum(const FieldParams& p)
      : cos_h(fovHalfCos(p.fov_h_deg)),
        sin_h(fovHalfSin(p.fov_h_deg)),
        cos_v(fovHalfCos(p.fov_v_deg)),
        sin_v(fovHalfSin(p.fov_v_deg)) {}
  // A full 360 deg must admit the point straight behind; sin(pi) rounds to 1e-16, not 0 (fovHalfSin gives 0).
  bool contains(const Eigen::Vector3d& p) const {
    return cos_h * std::abs(p.y()) <= sin_h * p.x() && cos_v * std::abs(p.z()) <= sin_v * p.x();
  }
};

/// FieldParams described once: v(ParamInfo, member) per member, in file order (key, unit, range). validate()
/// checks these ranges (and the two rules between members: the min_gap floor, mu within float); the scenario
/// reader and writer take keys and ranges from here. mode is the key "dynamic" (true: kDynamic).
template <ParamsOf<FieldParams> P, class V>
void visitParams(P&& p, V& v) {
  v(ParamInfo{"mu", "", kPositive}, p.mu);
  // Physical ranges: a deceleration a PAV brakes with (0.01 g to 10 g; below, eq 2's braking distance of a
  // 10 m/s approach passes 500 m), and a sphere of influence a sensor can fill.
  v(ParamInfo{"a_max", "m/s^2", Range{0.1, 100.0}, "a braking deceleration, 0.01 g to 10 g"}, p.a_max_mps2);
  v(ParamInfo{"r_soi", "m", Range{0.0, 500.0, true, false}, "a sensing range"}, p.r_soi_m);
  v(ParamInfo{"fov_h_deg", "deg", Range{0.0, 360.0, true, false}}, p.fov_h_deg);
  v(ParamInfo{"fov_v_deg", "deg", Range{0.0, 360.0, true, false}}, p.fov_v_deg);
  v(ParamInfo{"min_gap", "m", kPositive, "and at least minGapFloor_m(mu)"}, p.min_gap_m);
  v(ParamInfo{"dynamic", "", kAnyNumber, "true: kDynamic"}, p.mode);
}

/// The smallest min_gap validate() accepts for this mu [m]: sqrt(mu / sqrt(FLT_MAX)), about 3.3e-9 m for
/// mu = 20. It keeps the clamped weight mu / min_gap^2 of the float kernel at most sqrt(FLT_MAX) ~ 1.8e19,
/// so the factors that follow it (1 + v/a, v^2 / (a r) with r >= 1 um, 1/r, 256 points summed per lane)
/// have about 19 decades left before float overflows: the force of any finite cloud stays finite (at relative
/// speeds below about 1000 m/s, where c_p = c_n / r peaks at w v^2 / (a r^2) for r = 1 um). Below it
/// (about 2e-19 m for mu = 20) the weight alone overflows, the force becomes inf or NaN and the converter
/// drops the whole correction.
double minGapFloor_m(double mu);

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const FieldParams& params);

/// One point's potential and force (eqs 1-12, with the FOV of eq 4).
struct PointField {
  bool finite_input = true;     // false: the point or a velocity was NaN/inf; everything else is zero
  bool in_fov = false;          // inside both the horizontal and the vertical FOV (eq 4, read as "and")
  bool in_set = false;          // a member of U: in the FOV and r - r_m < r_soi (r_m from max(v_vo, 0))
  bool beyond_braking = false;  // approaching with r <= r_m: eq 3's infinite branch (force uses min_gap_m)
  double r_m = 0.0;             // distance to the point
  double v_vo_mps = 0.0;        // approach speed along the line of sight, eq 1
  double potential = 0.0;       // eq 3/4; +infinity when beyond_braking
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();  // eqs 10-12 (finite: min_gap_m clamp)
};

/// The field of a single point P at p_BP_B, the vehicle moving at v_WB_B, the point at v_WP_B.
PointField pointField(const FieldParams& params, const Eigen::Vector3d& p_BP_B, const Eigen::Vector3d& v_WB_B,
                      const Eigen::Vector3d& v_WP_B = Eigen::Vector3d::Zero());

/// The aggregate over a cloud (eq 13) and what the trainer records about it.
struct CloudField {
  Eigen::Vector3d force_sum_B = Eigen::Vector3d::Zero();    // sum over U of the point forces
  Eigen::Vector3d force_total_B = Eigen::Vector3d::Zero();  // eq 13: the sum divided by n = |U|
  std::size_t n_points = 0;                                 // points handed in
  std::size_t n_in_set = 0;                                 // n = |U|
  std::size_t n_nonfinite = 0;       // skipped: NaN or infinite coordinates or velocities
  std::size_t n_beyond_braking = 0;  // members of U approaching with r <= r_m (sessions record it per frame)
  double closest_m = 0.0;            // nearest finite point at any bearing; +inf for an empty cloud
};

/// Eq 13 over a cloud in a static world (all points share the vehicle's relative velocity).
/// Float input (what sensors give), float SIMD inside where the CPU has it.
CloudField cloudField(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                      const Eigen::Vector3d& v_WB_B);

/// Eq 13 with a velocity per point (moving obstacles). v_WP_B.size() must equal p_BP_B.size().
CloudField cloudField(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                      const Eigen::Vector3d& v_WB_B, std::span<const Eigen::Vector3f> v_WP_B);

/// Eq 13 over point fields already evaluated (the `field` tool's path): sums the members of U, divides by n.
CloudField aggregate(std::span<const PointField> points);

/// The plain reference: pointField() in double for every point, summed. The oracle the fast path is tested
/// against and the baseline of the benchmarks.
CloudField cloudFieldReference(const FieldParams& params, std::span<const Eigen::Vector3f> p_BP_B,
                               const Eigen::Vector3d& v_WB_B, std::span<const Eigen::Vector3f> v_WP_B = {});

}  // namespace pav::avoidance

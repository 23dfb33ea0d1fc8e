// The safety filter (assist.mode = filter; docs/field.md, "The safety filter"): the pilot's command changed
// as little as possible so that every sensed point, the ground and (for a camera) what the camera cannot
// see stay beyond a braking barrier, all at once. A control-barrier-function filter in the commanded
// acceleration (Xu & Sreenath, ICRA 2018; Singletary et al., RA-L 2022):
//   per constraint (unit n toward the point, gap d = range - hull - margin, closing speed v_n = v . n):
//     the closing speed u after a horizon T_h at closing acceleration s = n . a must still stop within the
//     gap left, braking at a_b after a lag T_b:  u T_b + u^2 / (2 a_b) <= d - (v_n + u) T_h / 2,
//   which bounds s linearly: n . a <= s_max(d, v_n); then
//     a_safe = argmin |a - a_pilot|^2  s.t. every bound   (qp3.hpp: exact, at most three active),
//   and the safe attitude and thrust are those that give a_safe. Where the pilot's acceleration meets every
//   bound the correction is zero exactly (the pilot's command passes bit for bit). The invariance argument,
//   its assumptions and what happens outside them are in docs/field.md.
// Pure Eigen and std, no I/O, no clock; the tick does not allocate once it has seen its largest cloud.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "avoidance/param_info.hpp"

namespace pav::avoidance {

struct FilterParams {
  // Kept beyond the hull from every sensed point [m]: at least the sampling's coverage radius (every
  // surface spot within this of a sample: a lattice of spacing s covers s / sqrt(2)), so that no spot of a
  // surface can reach the hull while every sample stays this far beyond it.
  double margin_m = 0.3;
  double brake_mps2 = 4.0;  // a_b: the deceleration the barrier plans with (the vehicle has g tan 45 deg)
  // T_h: how long a commanded closing acceleration is assumed held: the tilt loop's response (what is
  // commanded now acts for about that long), so the barrier is approached no faster than the loop follows.
  double horizon_s = 0.25;
  // T_b: the delay before braking takes effect, the tilt loop's (omega_n 12 rad/s, zeta 0.9: 90 % of a step
  // in 0.27 s; docs/vehicle.md); a closing speed u travels u T_b more before the braking distance.
  double lag_s = 0.25;
  // Kept inside the margin by the constraints, not by the breach check [m]: the closed loop's tracking error
  // (the tilt loop realises a commanded acceleration only after its lag) eats into this, not the margin.
  double slack_m = 0.05;
  Switch ground;                 // the ground as a surface (a downward range sensor: the height)
  double ground_margin_m = 0.1;  // kept between the hull and the ground [m]
  // Where a sensed surface blocks the way the pilot pushes (a sample within the keep distance of the straight
  // line ahead, within the braking distance and a metre), the horizontal push the filter removes is given
  // back as climb, then filtered again (so safety is never traded for it): the way over an obstacle the
  // paper's field finds. A speed limit beside walls (a street canyon) is not a block: no climb. Off: the
  // filter only removes (a pilot holding the stick at a wall stays at the wall).
  Switch deflect;
  // A camera sees a frustum (eq 4's FOV); directions outside it are treated as occupied at this range from
  // the centre [m], so the vehicle does not fly fast where nothing is seen. Not used with the points sensor
  // (it samples every direction).
  double unseen_m = 2.0;
  // A block seen is held this long after it was last seen [s]: the climb does not switch on and off with
  // each sample the line ahead grazes (each switch would flip the correction's sign).
  double block_hold_s = 0.5;
};

/// FilterParams described once (keys, units, ranges), as FieldParams: the scenario's "assist" section with
/// mode "filter".
template <ParamsOf<FilterParams> P, class V>
void visitParams(P&& p, V& v) {
  v(ParamInfo{"margin", "m", Range{0.0, 10.0, true, false}}, p.margin_m);
  v(ParamInfo{"brake", "m/s^2", Range{0.1, 9.0}}, p.brake_mps2);
  v(ParamInfo{"horizon", "s", Range{1e-3, 2.0}}, p.horizon_s);
  v(ParamInfo{"lag", "s", Range{0.0, 2.0}}, p.lag_s);
  v(ParamInfo{"slack", "m", Range{0.0, 1.0}}, p.slack_m);
  v(ParamInfo{"ground", "", kAnyNumber, "true or false"}, p.ground);
  v(ParamInfo{"ground_margin", "m", Range{0.0, 10.0}}, p.ground_margin_m);
  v(ParamInfo{"deflect", "", kAnyNumber, "true or false"}, p.deflect);
  v(ParamInfo{"unseen", "m", Range{0.0, 1000.0, true, false}}, p.unseen_m);
  v(ParamInfo{"block_hold", "s", Range{0.0, 60.0}}, p.block_hold_s);
}

/// Throws std::invalid_argument "assist.KEY = VALUE: RULE" for a value out of range.
void validate(const FilterParams& params);

/// The largest lattice spacing whose coverage radius (spacing / sqrt(2)) the margin covers [m].
double maxSpacingFor(const FilterParams& params);

/// What the filter needs of the vehicle.
struct FilterVehicle {
  double hull_m = 0.165;  // arm radius: the hull as a sphere about the centre
  double mass_kg = 4.0;
  double gravity_mps2 = 9.80665;
  double max_tilt_rad = 0.7853981633974483;
  double max_thrust_n = 78.45;
};

/// What the filter saw and did in one tick.
struct FilterTick {
  std::size_t n_points = 0;      // sensed points used (finite)
  std::size_t n_nonfinite = 0;   // skipped
  std::size_t n_candidates = 0;  // constraints that an achievable command could violate (the QP's rows)
  std::size_t n_sensed = 0;      // of them, sensed points (not the ground, not unseen directions)
  int n_active = 0;              // active at the solution
  bool changed = false;          // the pilot's command was changed
  bool feasible = true;          // false: no acceleration met every bound (the fallback braked)
  bool limited = false;          // the safe acceleration needed more tilt or thrust than the limits
  bool blocked = false;          // a sensed surface lies on the line the pilot pushes along (deflect)
  double nearest_m = 0.0;        // centre to the nearest sensed point [m]; +inf: none
  // The backup's least gap [m]: braking along the (relative) velocity after T_b, a straight path of D(|v|),
  // its closest approach to each sample less the keep distance (hull + margin); < 0: a breach.
  double barrier_m = 0.0;
  bool barrier_moving = false;       // the constraint with the least barrier is a moving point
  double barrier_range_m = 0.0;      // its centre distance [m]
  double barrier_closing_mps = 0.0;  // its closing speed [m/s]
  Eigen::Vector3d a_pilot_W = Eigen::Vector3d::Zero();  // the pilot's commanded acceleration
  Eigen::Vector3d a_safe_W = Eigen::Vector3d::Zero();   // the filter's
};

/// The filter of one session: constraints from each tick's cloud, then the pilot's command through the QP.
class SafetyFilter {
 public:
  /// fov_limited: the sensor is a camera whose frustum is field's FOV (unseen directions are occupied);
  /// converter: the correction's force equivalent (Correction::force_capped_B) uses its K.
  /// tick_s: the control period (filter() is called once a tick).
  SafetyFilter(const FilterParams& params, const FilterVehicle& vehicle, const FieldParams& field,
               const ConverterParams& converter, bool fov_limited, double tick_s = 0.005);

  /// This tick's constraints. points_B / velocities_B (empty: static) as the sensor delivers them (valid
  /// false: no fresh data: the last constraints are kept, moved with the vehicle's own motion); the
  /// vehicle's true pose and velocity. Never throws.
  void update(std::span<const Eigen::Vector3f> points_B, std::span<const Eigen::Vector3f> velocities_B,
              bool valid, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
              const Eigen::Vector3d& v_WB_W);

  /// The correction to add to the pilot's command (roll, pitch, thrust; the command convention of
  /// vehicle/command.hpp) so that the sum is the safe command; zero exactly when the command is safe.
  /// force_capped_B: the correction in eq 14's force units (pitch / K_x, -roll / K_y, thrust / K_z).
  Correction filter(double pilot_roll, double pilot_pitch, double pilot_thrust_n);

  const FilterTick& last() const { return tick_; }

  /// The acceleration (world, gravity included) a level-yaw command gives at steady state, and back (the
  /// inverse clamps to the limits and says whether it had to).
  Eigen::Vector3d acceleration(double roll, double pitch, double thrust_n) const;
  void command(const Eigen::Vector3d& a_W, double& roll, double& pitch, double& thrust_n,
               bool& limited) const;

 private:
  void addConstraint(const Eigen::Vector3d& n_W, double gap_m, double closing_mps, bool moving,
                     double range_m, double relief_mps2, double backup_gap_m);
  double boundFor(double gap_m, double closing_mps) const;
  Eigen::Vector3d solve(const Eigen::Vector3d& a_ref, bool& feasible, int& n_active) const;
  // The steps of update(): one point's barrier value and constraint, the fresh cloud's points.
  // keep: the centre's keep distance (hull + margin).
  double backupGap(const Eigen::Vector3d& r_W, const Eigen::Vector3d& v_rel, double keep) const;
  void addPoint(const Eigen::Vector3d& r_W, const Eigen::Vector3d& v_P_W, bool moving,
                const Eigen::Vector3d& v_WB_W, double keep);
  void addSensed(std::span<const Eigen::Vector3f> points_B, std::span<const Eigen::Vector3f> velocities_B,
                 const Eigen::Vector3d& p_WB, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W,
                 double keep);
  // The steps of filter(): the pilot's acceleration against every bound, the climb where a surface blocks
  // the push, the pilot's push given up within the limits (false: no scale fits).
  bool meetsEveryBound(const Eigen::Vector3d& a_W) const;
  void deflect(const Eigen::Vector3d& a0, Eigen::Vector3d& a, int& n_active);
  bool fitLimits(const Eigen::Vector3d& a0, Eigen::Vector3d& a) const;

  FilterParams params_;
  FilterVehicle vehicle_;
  ConverterParams converter_;
  bool fov_limited_;
  Frustum frustum_;
  double a_cap_;  // no achievable command accelerates more than this: a bound at or above it never binds
  double yaw_ = 0.0;
  Eigen::Vector3d v_W_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> unseen_B_;  // directions outside the frustum (fov_limited)
  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> bounds_;
  std::vector<Eigen::Vector3d> sensed_r_W_;  // the sensed candidates' positions relative to the centre
  double keep_m_ = 0.0;                      // hull + margin
  double tick_s_ = 0.005;
  double blocked_for_s_ = 0.0;  // how long the block is held after it was last seen (hysteresis)
  // The last valid cloud's candidates, in the world frame, for ticks without fresh data.
  struct Kept {
    Eigen::Vector3d p_W, v_W;
  };
  std::vector<Kept> kept_;
  FilterTick tick_;
};

}  // namespace pav::avoidance

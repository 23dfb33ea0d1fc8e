#include "avoidance/filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "avoidance/qp3.hpp"

namespace pav::avoidance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;  // a bound met within this [m/s^2] is met

}  // namespace

void validate(const FilterParams& p) {
  const RangeCheck ranges("assist");
  visitParams(p, ranges);
}

double maxSpacingFor(const FilterParams& p) {
  return std::sqrt(2.0) * p.margin_m;
}

SafetyFilter::SafetyFilter(const FilterParams& params, const FilterVehicle& vehicle, const FieldParams& field,
                           const ConverterParams& converter, bool fov_limited, double tick_s)
    : params_(params), vehicle_(vehicle), converter_(converter), fov_limited_(fov_limited), frustum_(field) {
  validate(params_);
  tick_s_ = std::isfinite(tick_s) && tick_s > 0.0 ? tick_s : 0.005;
  // |a| <= |thrust| / m + g for any command; twice that leaves room for the deflected reference.
  a_cap_ = 2.0 * (vehicle_.max_thrust_n / vehicle_.mass_kg + vehicle_.gravity_mps2);
  if (fov_limited_) {
    // The 26 directions of a cube's faces, edges and corners that the frustum does not contain.
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          const Eigen::Vector3d u = Eigen::Vector3d(x, y, z).normalized();
          if (!frustum_.contains(u)) unseen_B_.push_back(u);
        }
  }
  normals_.reserve(1024);
  bounds_.reserve(1024);
  kept_.reserve(1024);
  tick_.nearest_m = kInf;
  tick_.barrier_m = kInf;
}

double SafetyFilter::boundFor(double gap, double v_n) const {
  // The largest closing speed u after the horizon that still stops in the gap left:
  //   u T_b + u^2 / (2 a_b) <= gap - (v_n + u) T_h / 2   (for u > 0; for u <= 0 only the gap must stay >= 0).
  const double a = params_.brake_mps2, T = params_.horizon_s;
  const double beta = params_.lag_s + 0.5 * T;
  const double X = gap - 0.5 * v_n * T;
  const double u = X >= 0.0 ? a * (-beta + std::sqrt(beta * beta + 2.0 * X / a)) : 2.0 * gap / T - v_n;
  return (u - v_n) / T;
}

void SafetyFilter::addConstraint(const Eigen::Vector3d& n_W, double gap, double v_n, bool moving,
                                 double range_m, double relief, double backup_gap) {
  if (backup_gap < tick_.barrier_m) {
    tick_.barrier_m = backup_gap;
    tick_.barrier_moving = moving;
    tick_.barrier_range_m = range_m;
    tick_.barrier_closing_mps = v_n;
  }
  // relief: |v_t|^2 / rho, how fast passing the point by turns the closing speed away (d v_n / dt =
  // n . a - |v_t|^2 / rho for a fixed point): the closing acceleration the bound limits is n . a - relief.
  const double s = boundFor(gap - params_.slack_m, v_n) + relief;
  if (!(s < a_cap_)) return;  // no achievable command reaches it
  normals_.push_back(n_W);
  bounds_.push_back(s);
}

void SafetyFilter::update(std::span<const Eigen::Vector3f> points_B,
                          std::span<const Eigen::Vector3f> velocities_B, bool valid,
                          const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                          const Eigen::Vector3d& v_WB_W) {
  tick_ = FilterTick{};
  tick_.nearest_m = kInf;
  tick_.barrier_m = kInf;
  normals_.clear();
  bounds_.clear();
  sensed_r_W_.clear();
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  yaw_ = std::atan2(R_WB(1, 0), R_WB(0, 0));
  v_W_ = v_WB_W;
  if (!p_WB.allFinite() || !v_WB_W.allFinite() || !std::isfinite(yaw_)) {
    tick_.n_nonfinite = points_B.size();
    yaw_ = 0.0;
    v_W_.setZero();
    return;  // no state, no judgement: no constraints, filter() passes the pilot through; every point is
             // counted as non-finite (the runner's cloud_nonfinite event)
  }
  const double keep = vehicle_.hull_m + params_.margin_m;
  keep_m_ = keep;
  if (valid) {
    addSensed(points_B, velocities_B, p_WB, R_WB, v_WB_W, keep);
  } else {
    // No fresh data: the last candidates where they were (the vehicle's motion moves them in its frame).
    for (const Kept& k : kept_) addPoint(k.p_W - p_WB, k.v_W, !k.v_W.isZero(0.0), v_WB_W, keep);
  }
  tick_.n_sensed = normals_.size();
  if (params_.ground.on) {
    const double gap = p_WB.z() - vehicle_.hull_m - params_.ground_margin_m;
    const double down = std::max(-v_WB_W.z(), 0.0);
    addConstraint(-Eigen::Vector3d::UnitZ(), gap, -v_WB_W.z(), false, p_WB.z(), 0.0,
                  gap - (down * params_.lag_s + down * down / (2.0 * params_.brake_mps2)));
  }
  for (const Eigen::Vector3d& u_B : unseen_B_) {
    const Eigen::Vector3d n = R_WB * u_B;
    // Unseen space is a policy (slow where nothing is seen), not a surface: it never counts as a breach.
    addConstraint(n, params_.unseen_m - keep, v_WB_W.dot(n), false, params_.unseen_m, 0.0,
                  std::numeric_limits<double>::infinity());
  }
  tick_.n_candidates = normals_.size();
}

double SafetyFilter::backupGap(const Eigen::Vector3d& r_W, const Eigen::Vector3d& v_rel, double keep) const {
  // The backup: braking along the relative velocity after the lag, a straight path of length D(|v|). Its
  // closest approach to a point, less the centre's keep distance, is the point's barrier value h (< 0: the
  // backup would bring the hull inside the margin: a breach of the assumptions).
  const double speed = v_rel.norm();
  if (!(speed > 1e-9)) return r_W.norm() - keep;
  const Eigen::Vector3d dir = v_rel / speed;
  const double length = speed * params_.lag_s + speed * speed / (2.0 * params_.brake_mps2);
  const double t = std::clamp(r_W.dot(dir), 0.0, length);
  return (r_W - t * dir).norm() - keep;
}

void SafetyFilter::addPoint(const Eigen::Vector3d& r_W, const Eigen::Vector3d& v_P_W, bool moving,
                            const Eigen::Vector3d& v_WB_W, double keep) {
  const double rho = r_W.norm();
  if (!(rho > 1e-9)) return;
  tick_.nearest_m = std::min(tick_.nearest_m, rho);
  const Eigen::Vector3d n = r_W / rho, v_rel = v_WB_W - v_P_W;
  const double v_n = v_rel.dot(n);
  const double relief = (v_rel - v_n * n).squaredNorm() / rho;
  const std::size_t before = normals_.size();
  addConstraint(n, rho - keep, v_n, moving, rho, relief, backupGap(r_W, v_rel, keep));
  if (normals_.size() != before) sensed_r_W_.push_back(r_W);
}

void SafetyFilter::addSensed(std::span<const Eigen::Vector3f> points_B,
                             std::span<const Eigen::Vector3f> velocities_B, const Eigen::Vector3d& p_WB,
                             const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_WB_W, double keep) {
  kept_.clear();
  const bool per_point_v = !velocities_B.empty() && velocities_B.size() == points_B.size();
  for (std::size_t i = 0; i < points_B.size(); ++i) {
    const Eigen::Vector3d p_B = points_B[i].cast<double>();
    const Eigen::Vector3d v_B =
        per_point_v ? Eigen::Vector3d(velocities_B[i].cast<double>()) : Eigen::Vector3d::Zero();
    if (!p_B.allFinite() || !v_B.allFinite()) {
      ++tick_.n_nonfinite;
      continue;
    }
    ++tick_.n_points;
    const std::size_t before = normals_.size();
    const Eigen::Vector3d r_W = R_WB * p_B, v_W = R_WB * v_B;
    addPoint(r_W, v_W, per_point_v && !v_B.isZero(0.0), v_WB_W, keep);
    if (normals_.size() != before) kept_.push_back({p_WB + r_W, v_W});
  }
}

Eigen::Vector3d SafetyFilter::acceleration(double roll, double pitch, double thrust_n) const {
  // R_WB e3 for Z-Y-X Euler angles (yaw, pitch, roll), times thrust / m, minus gravity.
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw_), sy = std::sin(yaw_);
  const Eigen::Vector3d z_H(sp * cr, -sr, cp * cr);  // in the heading frame
  const Eigen::Vector3d z_W(cy * z_H.x() - sy * z_H.y(), sy * z_H.x() + cy * z_H.y(), z_H.z());
  return (thrust_n / vehicle_.mass_kg) * z_W - vehicle_.gravity_mps2 * Eigen::Vector3d::UnitZ();
}

void SafetyFilter::command(const Eigen::Vector3d& a_W, double& roll, double& pitch, double& thrust_n,
                           bool& limited) const {
  limited = false;
  Eigen::Vector3d f = a_W + vehicle_.gravity_mps2 * Eigen::Vector3d::UnitZ();  // specific thrust
  // Thrust only pushes along body +z: at least a little of it upward (a descent faster than free fall is
  // not there to be had).
  const double fz_min = 0.05 * vehicle_.gravity_mps2;
  if (f.z() < fz_min) f.z() = fz_min, limited = true;
  const double t = std::tan(vehicle_.max_tilt_rad);
  const double fh = f.head<2>().norm();
  if (fh > t * f.z()) {
    f.head<2>() *= t * f.z() / fh;
    limited = true;
  }
  const double f_max = vehicle_.max_thrust_n / vehicle_.mass_kg;
  if (f.norm() > f_max) {
    f *= f_max / f.norm();
    limited = true;
  }
  const double cy = std::cos(yaw_), sy = std::sin(yaw_);
  const Eigen::Vector3d f_H(cy * f.x() + sy * f.y(), -sy * f.x() + cy * f.y(), f.z());
  const double fn = f_H.norm();
  roll = std::asin(std::clamp(-f_H.y() / fn, -1.0, 1.0));
  pitch = std::atan2(f_H.x(), f_H.z());
  thrust_n = vehicle_.mass_kg * fn;
}

Eigen::Vector3d SafetyFilter::solve(const Eigen::Vector3d& a_ref, bool& feasible, int& n_active) const {
  const Qp3Result r = solveQp3(a_ref, normals_, bounds_, kTol);
  feasible = r.feasible;
  n_active = r.n_active;
  return r.a;
}

bool SafetyFilter::meetsEveryBound(const Eigen::Vector3d& a_W) const {
  bool safe = true;
  for (std::size_t i = 0; i < normals_.size() && safe; ++i) safe = normals_[i].dot(a_W) <= bounds_[i] + kTol;
  return safe;
}

void SafetyFilter::deflect(const Eigen::Vector3d& a0, Eigen::Vector3d& a, int& n_active) {
  // The horizontal push removed, given back upward, and the whole filtered again, where a surface blocks
  // the line the pilot pushes along (the pilot's horizontal acceleration, or the velocity without one).
  const double removed = (a0 - a).head<2>().norm();
  Eigen::Vector3d ahead(a0.x(), a0.y(), 0.0);
  if (ahead.norm() < 0.1) ahead = Eigen::Vector3d(v_W_.x(), v_W_.y(), 0.0);
  const double speed = v_W_.norm();
  const double look = keep_m_ + 1.0 + speed * params_.lag_s + speed * speed / (2.0 * params_.brake_mps2);
  bool blocked = false;
  if (ahead.norm() > 1e-6) {
    ahead.normalize();
    for (const Eigen::Vector3d& r : sensed_r_W_) {
      const double along = r.dot(ahead);
      if (along > 0.0 && along < look && (r - along * ahead).squaredNorm() < keep_m_ * keep_m_) {
        blocked = true;
        break;
      }
    }
  }
  blocked_for_s_ = blocked ? params_.block_hold_s : std::max(0.0, blocked_for_s_ - tick_s_);
  blocked = blocked || blocked_for_s_ > 0.0;
  tick_.blocked = blocked;
  if (!(removed > 1e-9 && blocked)) return;
  // While the pilot pushes into a surface, a descent asked at the same time is held (the way over is up);
  // the climb is the push removed.
  Eigen::Vector3d ref = a0;
  ref.z() = std::max(ref.z(), 0.0) + removed;
  bool f2 = true;
  int n2 = 0;
  const Eigen::Vector3d a2 = solve(ref, f2, n2);
  if (f2) a = a2, n_active = n2;
}

bool SafetyFilter::fitLimits(const Eigen::Vector3d& a0, Eigen::Vector3d& a) const {
  // The limits cut the safe acceleration: give up the pilot's push square to the bounds first (the
  // reference's horizontal part scaled down until the solution is within the limits).
  double lo = 0.0, hi = 1.0;
  Eigen::Vector3d a_ok = a;
  bool found = false;
  for (int k = 0; k < 12; ++k) {
    const double beta = 0.5 * (lo + hi);
    Eigen::Vector3d ref = a0;
    ref.head<2>() *= beta;
    bool fb = true, lb = false;
    int nb = 0;
    const Eigen::Vector3d ab = solve(ref, fb, nb);
    double r2 = 0, p2 = 0, t2 = 0;
    command(ab, r2, p2, t2, lb);
    if (fb && !lb) {
      lo = beta, a_ok = ab, found = true;
    } else {
      hi = beta;
    }
  }
  if (found) a = a_ok;
  return found;
}

Correction SafetyFilter::filter(double pilot_roll, double pilot_pitch, double pilot_thrust_n) {
  Correction out;
  const double tilt = vehicle_.max_tilt_rad;
  const double roll_p = std::clamp(pilot_roll, -tilt, tilt), pitch_p = std::clamp(pilot_pitch, -tilt, tilt);
  const double thrust_p = std::clamp(pilot_thrust_n, 0.0, vehicle_.max_thrust_n);
  const Eigen::Vector3d a0 = acceleration(roll_p, pitch_p, thrust_p);
  tick_.a_pilot_W = a0;
  tick_.a_safe_W = a0;
  if (!a0.allFinite()) {
    tick_.feasible = false;
    return out;
  }
  if (meetsEveryBound(a0)) return out;  // the pilot's command, untouched

  bool feasible = true;
  int n_active = 0;
  Eigen::Vector3d a = solve(a0, feasible, n_active);
  if (feasible && params_.deflect.on) deflect(a0, a, n_active);
  if (!feasible) {
    // No acceleration meets every bound (the vehicle is inside the margin on opposite sides, or closing
    // faster than a_b can stop): brake against the motion and hold height, the best left to do.
    const double v = v_W_.norm();
    a = v > 1e-6 ? Eigen::Vector3d(-params_.brake_mps2 / v * v_W_) : Eigen::Vector3d::Zero();
  }
  tick_.feasible = feasible;
  tick_.n_active = n_active;
  double roll = 0.0, pitch = 0.0, thrust = 0.0;
  bool limited = false;
  command(a, roll, pitch, thrust, limited);
  if (limited && feasible && fitLimits(a0, a)) command(a, roll, pitch, thrust, limited);
  tick_.limited = limited;
  tick_.changed = true;
  tick_.a_safe_W = a;
  out.roll = roll - roll_p;
  out.pitch = pitch - pitch_p;
  out.thrust = thrust - thrust_p;
  const Eigen::Vector3d K = converter_.u_max.cwiseQuotient(converter_.f_max);
  out.force_capped_B = Eigen::Vector3d(out.pitch / K.x(), -out.roll / K.y(), out.thrust / K.z());
  return out;
}

}  // namespace pav::avoidance

#include "avoidance/improved.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/check.hpp"

namespace pav::avoidance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGravity = 9.80665;  // the linearisation of eq 14's tilt into an acceleration
// Cells of the map: 21 bits per axis around the origin (+-2^20 cells: 105 km at 0.1 m).
constexpr std::int64_t kCellOffset = std::int64_t{1} << 20;
constexpr std::uint64_t kCellMask = (std::uint64_t{1} << 21) - 1;

// std::floor, exactly, without the libm call the baseline x86-64 target makes of it (it was the memory's
// largest cost): truncation toward zero, one less for a negative non-integer. |x| < 2^63 (the cast's range;
// beyond 2^52 every double is an integer and truncation is exact); the key keeps 21 bits of it anyway.
std::int64_t floorToInt(double x) {
  constexpr double kLimit = 9.2e18;
  x = std::clamp(x, -kLimit, kLimit);
  const auto t = static_cast<std::int64_t>(x);
  return static_cast<double>(t) > x ? t - 1 : t;
}

}  // namespace

void validate(const ImprovedParams& p, double hull_m) {
  const RangeCheck ranges("assist");
  visitParams(p, ranges);
  if (!(p.standoff_m > hull_m)) {
    core::rejectField("assist.standoff_m", p.standoff_m,
                      "must be beyond the vehicle's arm radius (" + core::shown(hull_m) +
                          " m): the spring saturates at the hull");
  }
  if (p.memory_capacity == 0 || p.memory_capacity > (std::size_t{1} << 24))
    core::rejectField("assist.memory_capacity", std::to_string(p.memory_capacity),
                      "must be in [1, 16777216]");
}

ImprovedAssist::ImprovedAssist(const FieldParams& field, const ConverterParams& converter,
                               const ImprovedParams& params, double hull_m, double hover_thrust_n)
    : field_(field),
      field_all_(field),
      converter_(converter),
      params_(params),
      hull_m_(hull_m),
      hover_thrust_n_(hover_thrust_n),
      frustum_(field) {
  validate(field_);
  validate(params_, hull_m_);
  field_all_.fov_h_deg = field_all_.fov_v_deg = 360.0;
  // The spring saturates the smallest horizontal F_max at the hull. Linearised, a force F tilts the vehicle
  // by K F (eq 14) and accelerates it by g K F: the loop is m x'' = -k x - c x' with omega^2 = g K k, and
  // the damper for the damping ratio zeta is c = 2 zeta omega / (g K).
  const double f_max = std::min(converter_.f_max.x(), converter_.f_max.y());
  const double gain = kGravity * converter_.u_max.x() / converter_.f_max.x();  // m/s^2 per force unit
  spring_ = f_max / (params_.standoff_m - hull_m_);
  ramp_mps_ =
      params_.ramp.on && field_.mode == FieldMode::kDynamic ? field_.a_max_mps2 * params_.ramp_s : 0.0;
  damper_ = 2.0 * params_.damping_ratio * std::sqrt(gain * spring_) / gain;
  memory_.reserve(params_.memory_capacity);
  springs_.reserve(4096);  // a face at the stand-off: some hundreds of points at the suite's density
  std::size_t slots = 1;
  int bits = 0;
  while (slots < 2 * params_.memory_capacity) slots <<= 1, ++bits;
  shift_ = 64 - std::max(bits, 1);
  index_.assign(slots, -1);
  mask_ = slots - 1;
  tick_.nearest_m = kInf;
}

bool ImprovedAssist::inFov(const Eigen::Vector3d& p) const {
  // Eq 4 as the sensor's frustum, as field.cpp tests it; omni: every direction (the SOI bounds the range).
  if (params_.omni.on) return true;
  return frustum_.contains(p);
}

std::uint64_t ImprovedAssist::keyOf(const Eigen::Vector3d& p_W) const {
  std::uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const auto c = floorToInt(p_W[k] / params_.memory_cell_m) + kCellOffset;
    key = (key << 21) | (static_cast<std::uint64_t>(c) & kCellMask);
  }
  return key;
}

std::size_t ImprovedAssist::slotOf(std::uint64_t key) const {
  // Fibonacci hashing: the product's top bits, which depend on every bit of the key. (Bits 20-34, as
  // before, depended only on z and the low bits of y: the cells of a wall along x all shared one slot, and
  // the probe chains made the memory most of the improved tick.) The slot decides only where a cell is
  // found, never which cells the map holds or their order: the field is the same.
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_;
}

void ImprovedAssist::remember(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, double t_s,
                              std::size_t i) {
  const std::uint64_t key = keyOf(p_W);
  // The sensor's point i usually falls in the cell it fell in last tick (a static surface, the same
  // sample): that cell, if it still holds this key (keys are unique in the map), is the one the hash finds.
  if (i < last_cell_.size()) {
    const std::int32_t k = last_cell_[i];
    if (k >= 0 && static_cast<std::size_t>(k) < memory_.size()) {
      Cell& c = memory_[static_cast<std::size_t>(k)];
      if (c.key == key) {
        c.p_W = p_W, c.v_W = v_W, c.t_seen = t_s, c.seen_tick = tick_count_;
        return;
      }
    }
  }
  std::size_t slot = slotOf(key);
  while (index_[slot] >= 0) {
    Cell& c = memory_[static_cast<std::size_t>(index_[slot])];
    if (c.key == key) {
      c.p_W = p_W, c.v_W = v_W, c.t_seen = t_s, c.seen_tick = tick_count_;
      if (i < last_cell_.size()) last_cell_[i] = index_[slot];
      return;
    }
    slot = (slot + 1) & mask_;
  }
  if (memory_.size() >= params_.memory_capacity) {
    ++tick_.n_dropped;
    return;
  }
  index_[slot] = static_cast<std::int32_t>(memory_.size());
  if (i < last_cell_.size()) last_cell_[i] = index_[slot];
  memory_.push_back({p_W, v_W, t_s, key, tick_count_});
}

void ImprovedAssist::reindex() {
  std::fill(index_.begin(), index_.end(), -1);
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    std::size_t slot = slotOf(memory_[i].key);
    while (index_[slot] >= 0) slot = (slot + 1) & mask_;
    index_[slot] = static_cast<std::int32_t>(i);
  }
}

// What every point of a tick is judged with: body to world and back, the vehicle's velocity in B, the FOV's
// frame (the body for a strapped-down camera, the level heading frame for a gimballed one), and the bounds of
// the shortcut for points certainly outside U (use()).
struct ImprovedAssist::Scan {
  Eigen::Matrix3d R_WB, R_BW, R_FB;
  Eigen::Vector3d v_WB_B;
  double d_s, half_inv_a, soi_margin;
  bool dynamic;
};

// What the points of a tick add up to: eq 13's sum, the stand-off springs' sum and how many pushed.
struct ImprovedAssist::Sums {
  Eigen::Vector3d dyn = Eigen::Vector3d::Zero(), spring = Eigen::Vector3d::Zero();
  std::size_t n_spring = 0;
};

CloudField ImprovedAssist::update(std::span<const Eigen::Vector3f> points_B,
                                  std::span<const Eigen::Vector3f> velocities_B, bool valid,
                                  const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                                  const Eigen::Vector3d& v_WB_W, double t_s) {
  tick_ = ImprovedTick{};
  tick_.nearest_m = kInf;
  CloudField out;
  out.closest_m = kInf;
  out.n_points = valid ? points_B.size() : 0;
  Scan fr;
  fr.R_WB = q_WB.normalized().toRotationMatrix();
  fr.R_BW = fr.R_WB.transpose();
  fr.v_WB_B = fr.R_BW * v_WB_W;
  up_B_ = fr.R_BW.col(2);
  if (!fr.v_WB_B.allFinite() || !p_WB.allFinite()) {
    out.n_nonfinite = out.n_points;
    return out;  // no velocity, no judgement (as cloudField)
  }
  fr.R_FB = Eigen::Matrix3d::Identity();
  if (params_.level_fov.on) {
    const double yaw = std::atan2(fr.R_WB(1, 0), fr.R_WB(0, 0));
    fr.R_FB = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * fr.R_WB;
  }
  fr.d_s = params_.standoff_m;
  fr.dynamic = field_.mode == FieldMode::kDynamic;
  fr.half_inv_a = 0.5 / field_.a_max_mps2;
  fr.soi_margin = field_.r_soi_m + 1e-9 * (1.0 + field_.r_soi_m);
  ++tick_count_;  // a cell seen this tick carries it (no sweep to clear a flag)
  if (params_.memory.on && valid && last_cell_.size() < points_B.size())
    last_cell_.resize(points_B.size(), -1);  // grows with the cloud only (then the tick allocates no more)
  Sums sums;
  springs_.clear();
  if (valid) senseCloud(points_B, velocities_B, p_WB, t_s, fr, sums, out);
  if (params_.memory.on) recallMemory(valid, p_WB, t_s, fr, sums, out);
  out.n_points += tick_.n_memory;
  resultant(sums, out);
  if (params_.slew.on) out.force_total_B = slewed(out.force_total_B, t_s);
  t_last_ = t_s;
  started_ = true;
  authorityBands(p_WB, v_WB_W);
  return out;
}

void ImprovedAssist::use(const Eigen::Vector3d& p_B, double r, const Eigen::Vector3d& v_WP_B, const Scan& fr,
                         Sums& sums, CloudField& out) {
  // A point certainly outside U (beyond the SOI even at the braking distance of its whole relative speed)
  // and beyond the stand-off needs only its range and, if it is the nearest, its v_vo: both as pointField
  // computes them, so the result is the same without evaluating eqs 1-12. r: p_B.norm(), which the caller
  // has computed already.
  const double d_s = fr.d_s;
  const Eigen::Vector3d v_rel = fr.v_WB_B - v_WP_B;
  if (r > d_s && r > 1e-3 && v_rel.allFinite() &&
      r - (fr.dynamic ? v_rel.squaredNorm() * fr.half_inv_a : 0.0) > fr.soi_margin) {
    if (r < tick_.nearest_m) {
      const Eigen::Vector3d n = p_B / r;
      tick_.nearest_m = r;
      tick_.nearest_dir_B = n;
      tick_.approach_mps = fr.dynamic ? v_rel.dot(n) : 0.0;
    }
    return;
  }
  const PointField pf = pointField(field_all_, p_B, fr.v_WB_B, v_WP_B);
  if (!pf.finite_input) {
    ++out.n_nonfinite;
    return;
  }
  if (pf.r_m < tick_.nearest_m) {
    tick_.nearest_m = pf.r_m;
    tick_.nearest_dir_B = p_B / pf.r_m;
    tick_.approach_mps = pf.v_vo_mps;
  }
  if (pf.in_set) {
    ++out.n_in_set;
    out.n_beyond_braking += pf.beyond_braking ? 1 : 0;
    if (pf.v_vo_mps > 0.0) ++tick_.n_approaching;
    // With no dilution the average is over the approaching points, so only theirs is summed (a static
    // field's receding points push too, and would be divided by a count that leaves them out).
    if (!params_.no_dilution.on || pf.v_vo_mps > 0.0) {
      // The ramp: eq 11 steps from 0 to mu / gap^2 as v_vo crosses 0; scaled by v_vo / v_ramp below v_ramp.
      const double s =
          ramp_mps_ > 0.0 && pf.v_vo_mps < ramp_mps_ ? std::max(pf.v_vo_mps, 0.0) / ramp_mps_ : 1.0;
      sums.dyn += s * pf.force_B;
    }
  }
  if (params_.standoff.on && pf.r_m < d_s) {
    // Push only: a receding point's damping may cancel the spring, never pull the vehicle in.
    const double v = params_.damping.on ? pf.v_vo_mps : 0.0;
    const double push = std::max(0.0, spring_ * (d_s - pf.r_m) + damper_ * v);
    sums.spring -= push * (p_B / pf.r_m);
    ++sums.n_spring;
    if (push > 0.0) springs_.push_back({p_B / pf.r_m, push});
  }
}

void ImprovedAssist::senseCloud(std::span<const Eigen::Vector3f> points_B,
                                std::span<const Eigen::Vector3f> velocities_B, const Eigen::Vector3d& p_WB,
                                double t_s, const Scan& fr, Sums& sums, CloudField& out) {
  const bool per_point_v = velocities_B.size() == points_B.size() && !velocities_B.empty();
  for (std::size_t i = 0; i < points_B.size(); ++i) {
    const Eigen::Vector3d p_B = points_B[i].cast<double>();
    if (!p_B.allFinite()) {
      ++out.n_nonfinite;
      continue;
    }
    const double r = p_B.norm();
    out.closest_m = std::min(out.closest_m, r);
    if (!inFov(fr.R_FB * p_B)) continue;  // not seen: the camera does not look there
    const Eigen::Vector3d v_WP_B =
        per_point_v ? Eigen::Vector3d(velocities_B[i].cast<double>()) : Eigen::Vector3d::Zero();
    use(p_B, r, v_WP_B, fr, sums, out);
    if (params_.memory.on && v_WP_B.allFinite()) remember(p_WB + fr.R_WB * p_B, fr.R_WB * v_WP_B, t_s, i);
  }
}

void ImprovedAssist::recallMemory(bool valid, const Eigen::Vector3d& p_WB, double t_s, const Scan& fr,
                                  Sums& sums, CloudField& out) {
  // What was seen and is out of view now enters the field where the vehicle's motion has put it; what is
  // in view and was not seen is gone (free space, or a mover that left); old or far points are forgotten.
  const double keep_m = field_.r_soi_m + 2.0 * field_.r_soi_m;  // beyond the SOI at the braking limit
  std::size_t kept = 0;
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    const Cell& c = memory_[i];
    if (c.seen_tick != tick_count_) {
      // With omni every direction is in view: a cell not seen this tick is gone (the test below would
      // drop it after moving it into the body frame; the same, without the arithmetic).
      if (valid && params_.omni.on) continue;
      const double age = t_s - c.t_seen;
      const Eigen::Vector3d p_B = fr.R_BW * (c.p_W + age * c.v_W - p_WB);
      const double r = p_B.norm();
      if (age > params_.memory_s || r > keep_m || (valid && inFov(fr.R_FB * p_B))) continue;
      use(p_B, r, fr.R_BW * c.v_W, fr, sums, out);
      ++tick_.n_memory;
    }
    if (kept != i) memory_[kept] = c;
    ++kept;
  }
  if (kept != memory_.size()) {
    memory_.resize(kept);
    reindex();
  }
}

void ImprovedAssist::resultant(const Sums& sums, CloudField& out) {
  const std::size_t n = params_.no_dilution.on ? tick_.n_approaching : out.n_in_set;
  out.force_sum_B = sums.dyn;
  const Eigen::Vector3d dyn =
      n > 0 ? Eigen::Vector3d(sums.dyn / static_cast<double>(n)) : Eigen::Vector3d::Zero();
  tick_.standoff_force_B = sums.n_spring > 0
                               ? Eigen::Vector3d(sums.spring / static_cast<double>(sums.n_spring))
                               : Eigen::Vector3d::Zero();
  // The surface's direction for the authority rule: the pushes of the points within the stand-off that lie
  // within 60 deg of the nearest point's direction, summed (each weighted by its push). On a face that is
  // its normal whatever the points' scatter; the nearest point's direction alone leans toward wherever that
  // one point happens to lie (inside a volume-sampled cube), and a push square to it creeps into the face.
  // The cone keeps one surface: between two walls (a narrow gap) their pushes would cancel and the
  // resultant's direction would follow the noise.
  Eigen::Vector3d surface = Eigen::Vector3d::Zero();
  for (const Spring& sp : springs_)
    if (sp.dir_B.dot(tick_.nearest_dir_B) >= 0.5) surface += sp.push * sp.dir_B;
  const double surface_norm = surface.norm();
  tick_.surface_dir_B = surface_norm > 1e-12 ? Eigen::Vector3d(surface / surface_norm) : tick_.nearest_dir_B;
  out.force_total_B = dyn + tick_.standoff_force_B;
}

Eigen::Vector3d ImprovedAssist::slewed(const Eigen::Vector3d& force_B, double t_s) {
  const Eigen::Vector3d capped = force_B.cwiseMax(-converter_.f_max).cwiseMin(converter_.f_max);
  const double dt = started_ ? std::max(t_s - t_last_, 0.0) : 0.0;
  const Eigen::Vector3d step = converter_.f_max * (dt / params_.slew_s);
  for (int k = 0; k < 3; ++k) {
    // Only growth is limited: a release (toward zero, to zero on a change of sign) is taken at once, for
    // a push held after its cause has gone carries the vehicle into what lies beyond (docs/field.md, (e)).
    double& s = slewed_[k];
    const double c = capped[k];
    if (s * c < 0.0) s = 0.0;
    if (std::abs(c) <= std::abs(s))
      s = c;
    else
      s += std::clamp(c - s, -step[k], step[k]);
  }
  return slewed_;
}

void ImprovedAssist::authorityBands(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB_W) {
  const double d_s = params_.standoff_m;
  if (params_.ground.on) {
    // The ground as the surface of the authority band: the height of the centre, the descent's speed.
    const double h = p_WB.z(), v = std::max(-v_WB_W.z(), 0.0);
    const double band = std::max(d_s - hull_m_, v * v / (2.0 * field_.a_max_mps2));
    tick_.ground = std::clamp((d_s + band - h) / band, 0.0, 1.0);
  }
  if (params_.authority.on && std::isfinite(tick_.nearest_m)) {
    // Full authority at the stand-off, none beyond it plus the braking distance of the approach (at least
    // the spring's length, so a hover near a face is not a cliff edge).
    const double v = std::max(tick_.approach_mps, 0.0);
    const double band = std::max(d_s - hull_m_, v * v / (2.0 * field_.a_max_mps2));
    tick_.authority = std::clamp((d_s + band - tick_.nearest_m) / band, 0.0, 1.0);
  }
}

Correction ImprovedAssist::authority(const Correction& assist, double pilot_roll, double pilot_pitch,
                                     double pilot_thrust_n) const {
  Correction out = assist;
  if (params_.authority.on && tick_.authority > 0.0)
    out = authorityRule(assist, pilot_roll, pilot_pitch, pilot_thrust_n);
  if (out.thrust < 0.0) out.thrust *= 1.0 - tick_.ground;  // 0 with the switch off
  return out;
}

Correction ImprovedAssist::authorityRule(const Correction& assist, double pilot_roll, double pilot_pitch,
                                         double pilot_thrust_n) const {
  // The pilot's command in eq 14's force units: pitch = K_x F_x, roll = -K_y F_y, thrust - hover = K_z F_z.
  const Eigen::Vector3d K = converter_.u_max.cwiseQuotient(converter_.f_max);
  const Eigen::Vector3d F_p(pilot_pitch / K.x(), -pilot_roll / K.y(),
                            (pilot_thrust_n - hover_thrust_n_) / K.z());
  const Eigen::Vector3d& n = tick_.surface_dir_B;
  const double push = F_p.dot(n);
  if (!(push > 0.0)) return assist;  // moving away or along: the pilot's
  const Eigen::Vector3d dF = -tick_.authority * push * n;
  Correction out = assist;
  out.pitch += K.x() * dF.x();
  out.roll -= K.y() * dF.y();
  out.thrust += K.z() * dF.z();
  if (params_.deflect.on) {
    // Up along the surface: world up without its part along the surface's direction.
    const Eigen::Vector3d up_t = up_B_ - up_B_.dot(n) * n;
    if (up_t.norm() > 0.1) {  // not under or over a flat surface (then there is no way up along it)
      // The removed push as an acceleration: its horizontal force units tilt K_x per unit, a tilt theta
      // accelerates g tan(theta) ~ g theta, i.e. hover_thrust * theta as thrust.
      const double accel_share = K.x() * tick_.authority * push;  // rad of tilt ~ g-fractions
      out.thrust += hover_thrust_n_ * accel_share * up_t.normalized().dot(up_B_) / up_B_.norm();
    }
  }
  return out;
}

}  // namespace pav::avoidance

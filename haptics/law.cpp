#include "haptics/law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/check.hpp"
#include "core/names.hpp"
#include "core/units.hpp"

namespace pav::haptics {
namespace {

using core::kPi;
constexpr core::EnumName<Law> kLawNames[] = {{Law::kOff, "off"},
                                             {Law::kForce, "force"},
                                             {Law::kStiffness, "stiffness"},
                                             {Law::kVibration, "vibration"},
                                             {Law::kFilter, "filter"}};
// A value outside the enum is "ttc", the first.
constexpr core::EnumName<VibrationSource> kVibrationSourceNames[] = {
    {VibrationSource::kTimeToCollision, "ttc"}, {VibrationSource::kPotential, "potential"}};
// A shaped channel this close to a zero target is zero: the low-pass never reaches it exactly, and a cue
// that is "almost off" must be off (a rumble motor at 1 of 65535, "active" for ever). Below one 16-bit step.
constexpr double kSnapToZero = 1e-5;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

double clampSym(double v, double cap, bool& clipped) {
  if (v > cap) {
    clipped = true;
    return cap;
  }
  if (v < -cap) {
    clipped = true;
    return -cap;
  }
  return v;
}

}  // namespace

const char* lawName(Law law) {
  return core::nameOf(kLawNames, law);
}

bool lawFromName(const std::string& name, Law& out) {
  return core::valueOf(kLawNames, name, out);
}

const char* vibrationSourceName(VibrationSource s) {
  return core::nameOf(kVibrationSourceNames, s);
}

bool vibrationSourceFromName(const std::string& name, VibrationSource& out) {
  return core::valueOf(kVibrationSourceNames, name, out);
}

void validate(const HapticsParams& p) {
  const core::RangeCheck check("haptics");
  visitParams(p, check);
  if (!(p.ttc_full_s < p.ttc_alert_s)) {
    core::rejectField("haptics.ttc_full", std::to_string(p.ttc_full_s),
                      "must be below ttc_alert (" + std::to_string(p.ttc_alert_s) + " s)");
  }
}

HapticLaw::HapticLaw(const HapticsParams& params) : params_(params) {
  validate(params_);
}

std::array<double, 3> HapticLaw::targets(const CueInput& in, bool& saturated) const {
  const HapticsParams& p = params_;
  std::array<double, 3> x{0.0, 0.0, 0.0};
  saturated = false;
  if (!in.valid || !in.F_rep_B.allFinite() || p.law == Law::kOff) return x;
  // The stick axes along the force: +roll is right (-y), +pitch forward (+x), +throttle up (+z): the
  // directions the converter's correction moves the stick (avoidance/converter.hpp).
  const Eigen::Vector3d push(-in.F_rep_B.y(), in.F_rep_B.x(), in.F_rep_B.z());
  // A point within its braking distance has an infinite potential: full scale, clipped below.
  const double potential = std::isnan(in.potential) ? 0.0 : std::max(in.potential, 0.0);
  const double level = p.gain * std::min(potential / p.potential_full_scale, 1e6);
  switch (p.law) {
    case Law::kForce:
      for (int i = 0; i < 3; ++i) x[i] = p.gain * push[i] / p.force_full_scale;
      break;
    case Law::kFilter:
      for (std::size_t i = 0; i < 3; ++i)
        x[i] = std::isfinite(in.correction[i]) ? p.gain * in.correction[i] : 0.0;
      break;
    case Law::kStiffness: {
      const double n = push.norm();
      if (n > 0.0) {
        // The level saturates before it is shared out, so the stiffest side keeps pointing at the obstacle.
        const double l = clampSym(level, p.saturation, saturated);
        // Stiffer toward the obstacle: the side opposite the push, weighted by the push's share of each axis.
        for (int i = 0; i < 3; ++i) x[i] = -l * push[i] / n;
      }
      break;
    }
    case Law::kVibration:
      if (p.vibration_source == VibrationSource::kPotential) {
        x[0] = level;
      } else if (in.ttc_s < p.ttc_alert_s) {  // NaN compares false: no alert
        x[0] = p.gain * std::clamp((p.ttc_alert_s - in.ttc_s) / (p.ttc_alert_s - p.ttc_full_s), 0.0, 1.0);
      }
      break;
    case Law::kOff:
      break;
  }
  for (double& v : x) v = clampSym(v, p.saturation, saturated);
  return x;
}

Cue HapticLaw::step(const CueInput& in, double dt_s) {
  Cue cue;
  cue.law = params_.law;
  const std::array<double, 3> x = targets(in, cue.saturated);
  const double dt = std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : 0.0;
  const double a = 1.0 - std::exp(-2.0 * kPi * params_.cutoff_hz * dt);
  const double max_step = params_.slew_rate_per_s * dt;
  for (std::size_t i = 0; i < 3; ++i) {
    y_[i] += std::clamp(a * (x[i] - y_[i]), -max_step, max_step);
    if (x[i] == 0.0 && std::abs(y_[i]) < kSnapToZero) y_[i] = 0.0;
  }
  switch (params_.law) {
    case Law::kForce:
    case Law::kFilter:
      cue.axes = y_;
      cue.intensity = std::min(std::sqrt(y_[0] * y_[0] + y_[1] * y_[1] + y_[2] * y_[2]), 1.0);
      break;
    case Law::kStiffness:
      cue.stiffness = y_;
      for (std::size_t i = 0; i < 3; ++i) {
        const double d = std::clamp(in.stick[static_cast<std::size_t>(kCueStickChannel[i])], -1.0, 1.0);
        // A spring only on the obstacle's side: a deflection toward it is pushed back to centre.
        cue.axes[i] = d * y_[i] > 0.0 ? -std::abs(y_[i]) * d : 0.0;
        cue.intensity = std::max(cue.intensity, std::abs(y_[i]));
      }
      break;
    case Law::kVibration:
      cue.vibration = std::clamp(y_[0], 0.0, 1.0);
      cue.intensity = cue.vibration;
      break;
    case Law::kOff:
      break;
  }
  cue.active = cue.intensity > 0.0;
  return cue;
}

FieldSummary summarizeField(const avoidance::FieldParams& field, std::span<const Eigen::Vector3f> points_B,
                            std::span<const Eigen::Vector3f> velocities_B, const Eigen::Vector3d& v_WB_B) {
  FieldSummary out;
  if (!v_WB_B.allFinite()) return out;
  const bool moving = velocities_B.size() == points_B.size() && !velocities_B.empty();
  const bool dynamic = field.mode == avoidance::FieldMode::kDynamic;
  const double a = field.a_max_mps2;
  const double reach_static = field.r_soi_m + v_WB_B.squaredNorm() / (2.0 * a);
  // The potential of a member of U falls strictly with its key (eq 3: the gap r - r_m; the static field: r),
  // so the largest is the smallest key's. A point is evaluated by the field's own pointField (FOV, U) only
  // when its key or its time to collision beats the best so far: a few dozen calls per cloud, not one per
  // point. The key is computed with pointField's own operations, so the choice matches it bit for bit.
  double best_key = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points_B.size(); ++i) {
    const Eigen::Vector3f& pf = points_B[i];
    const Eigen::Vector3d v_WP =
        moving ? Eigen::Vector3d(velocities_B[i].cast<double>()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d v_rel = v_WB_B - v_WP;
    // No point beyond this reach can be in U (eq 3: r - v_vo^2 / 2a < r_soi, v_vo <= |v_rel|).
    const double reach = moving ? field.r_soi_m + v_rel.squaredNorm() / (2.0 * a) : reach_static;
    const double r2 = static_cast<double>(pf.squaredNorm());
    if (!(r2 < reach * reach)) continue;  // also skips NaN
    const Eigen::Vector3d p = pf.cast<double>();
    const double r = p.norm();
    if (!(r > 0.0)) continue;
    const double v_vo = v_rel.dot(p / r);
    const double v_app = std::max(v_vo, 0.0);
    // Receding points of the dynamic field are in U but have no potential; the static field ignores speed.
    const double key = dynamic ? (v_vo > 0.0 ? r - v_app * v_app / (2.0 * a) : kInfinity) : r;
    const double ttc = v_vo > 0.0 ? r / v_vo : kInfinity;
    if (!(key < best_key) && !(ttc < out.ttc_s)) continue;
    const avoidance::PointField f = avoidance::pointField(field, p, v_WB_B, v_WP);
    if (!f.finite_input || !f.in_set) continue;
    if (key < best_key) {
      best_key = key;
      out.potential = std::max(out.potential, f.potential);
    }
    out.ttc_s = std::min(out.ttc_s, ttc);
  }
  return out;
}

}  // namespace pav::haptics

// The paper's converter (Section IV-C, eq 14): repulsive force -> control correction.
//
// Force axes are body FLU; control follows vehicle/command.hpp's convention:
//   pitch  = +K_x F_x   (a force toward -x pitches the nose up: the vehicle slows)
//   roll   = -K_y F_y   (a force toward +y, left, rolls left: the vehicle moves left)
//   thrust = +K_z F_z   (a force toward +z adds thrust)
// with K = u_max / F_max per axis, after capping each axis at +-F_max.
#pragma once

#include <Eigen/Core>

#include "avoidance/param_info.hpp"

namespace pav::avoidance {

struct ConverterParams {
  Eigen::Vector3d f_max{10.0, 10.0, 10.0};  // per body axis, the paper's 10
  // Control at F_max, per force axis: x -> pitch [rad], y -> roll [rad], z -> thrust [N].
  // Defaults: 45 deg and the paper's thrust 500 mapped onto T_max = 78.45 N (docs/vehicle.md).
  Eigen::Vector3d u_max{0.7853981633974483, 0.7853981633974483, 78.45};
  double deadband =
      0.0;  // |correction| below this is zeroed, in each channel's unit (0.1 in the experiments)
  // Authority limit: when > 0, each correction is capped at this fraction of the pilot's full range
  // (pilot_range). 0 = off, as in the paper.
  double authority_fraction = 0.0;
  Eigen::Vector3d pilot_range{0.7853981633974483, 0.7853981633974483, 78.45};  // same axes as u_max
};

/// ConverterParams described once, as FieldParams (field.hpp): keys, units and ranges in file order, for
/// validate() and the scenario reader and writer (the keys share the scenario's field section).
template <ParamsOf<ConverterParams> P, class V>
void visitParams(P&& p, V& v) {
  v(ParamInfo{"f_max", "N", kPositive}, p.f_max);
  v(ParamInfo{"u_max", "rad, rad, N", kPositive}, p.u_max);
  v(ParamInfo{"deadband", "each channel's unit", kNonNegative}, p.deadband);
  v(ParamInfo{"authority_fraction", "", Range{0.0, 1.0}, "0 = off"}, p.authority_fraction);
  v(ParamInfo{"pilot_range", "rad, rad, N", kPositive}, p.pilot_range);
}

/// Throws std::invalid_argument naming the field and value if a parameter is out of range.
void validate(const ConverterParams& params);

/// The correction the avoidance adds to the pilot's command.
struct Correction {
  double roll = 0.0;
  double pitch = 0.0;
  double thrust = 0.0;
  Eigen::Vector3d force_capped_B = Eigen::Vector3d::Zero();  // the force after the F_max cap
};

/// Eq 14 with cap, dead-band and the optional authority limit. A non-finite force gives no correction.
Correction convert(const ConverterParams& params, const Eigen::Vector3d& force_B);

}  // namespace pav::avoidance

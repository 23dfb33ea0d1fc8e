#include "avoidance/converter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pav::avoidance {
namespace {

double deadband(double u, double band) {
  return std::abs(u) < band ? 0.0 : u;
}

}  // namespace

void validate(const ConverterParams& p) {
  const RangeCheck ranges("converter");
  visitParams(p, ranges);
}

Correction convert(const ConverterParams& params, const Eigen::Vector3d& force_B) {
  Correction out;
  if (!force_B.allFinite()) return out;  // degrade to no correction; the caller records the event
  out.force_capped_B = force_B.cwiseMax(-params.f_max).cwiseMin(params.f_max);
  Eigen::Vector3d u = params.u_max.cwiseQuotient(params.f_max).cwiseProduct(out.force_capped_B);  // eq 14
  if (params.authority_fraction > 0.0) {
    const Eigen::Vector3d cap = params.authority_fraction * params.pilot_range;
    u = u.cwiseMax(-cap).cwiseMin(cap);
  }
  out.pitch = deadband(u.x(), params.deadband);
  out.roll = deadband(-u.y(), params.deadband);
  out.thrust = deadband(u.z(), params.deadband);
  return out;
}

}  // namespace pav::avoidance

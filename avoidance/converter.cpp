#include "avoidance/converter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pav::avoidance {
namespace {

void requireAxes(const Eigen::Vector3d& v, const char* field, bool allow_zero) {
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(v[i]) && (v[i] > 0.0 || (allow_zero && v[i] == 0.0))) continue;
    std::ostringstream msg;
    msg << "converter." << field << "[" << i << "] = " << v[i] << ": must be a positive number";
    throw std::invalid_argument(msg.str());
  }
}

double deadband(double u, double band) { return std::abs(u) < band ? 0.0 : u; }

}  // namespace

void validate(const ConverterParams& p) {
  requireAxes(p.f_max, "f_max", false);
  requireAxes(p.u_max, "u_max", false);
  requireAxes(p.pilot_range, "pilot_range", false);
  if (!(std::isfinite(p.deadband) && p.deadband >= 0.0)) {
    std::ostringstream msg;
    msg << "converter.deadband = " << p.deadband << ": must be a number >= 0";
    throw std::invalid_argument(msg.str());
  }
  if (!(std::isfinite(p.authority_fraction) && p.authority_fraction >= 0.0 && p.authority_fraction <= 1.0)) {
    std::ostringstream msg;
    msg << "converter.authority_fraction = " << p.authority_fraction << ": must be in [0, 1] (0 = off)";
    throw std::invalid_argument(msg.str());
  }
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

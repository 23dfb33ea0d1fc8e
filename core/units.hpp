// Pi and the degree conversions, spelled once. The conversions are the expressions the code used before they
// were named (x * kPi / 180.0, x * 180.0 / kPi, left to right): pinned results depend on their rounding, so
// do not reassociate them. The factors are for code whose pinned results multiply by one (x * kDegPerRad
// rounds differently from radToDeg(x)).
#pragma once

namespace pav::core {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

/// deg * kPi / 180.0.
constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
/// rad * 180.0 / kPi.
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

}  // namespace pav::core

#include "input/flight_mode.hpp"

#include <algorithm>
#include <cmath>

#include "core/names.hpp"

namespace pav::input {

namespace {

// The names, then the other spellings the config accepts (nameOf gives the first listed for a mode).
constexpr core::EnumName<FlightMode> kFlightModeNames[] = {
    {FlightMode::kManual, "manual"}, {FlightMode::kAltitude, "altitude"}, {FlightMode::kPosition, "position"},
    {FlightMode::kManual, "raw"},    {FlightMode::kManual, "acro"},       {FlightMode::kAltitude, "alt"},
    {FlightMode::kPosition, "pos"}};

}  // namespace

const char* flightModeName(FlightMode mode) {
  return core::nameOf(kFlightModeNames, mode);
}

bool flightModeFromName(const std::string& name, FlightMode& mode) {
  return core::valueOf(kFlightModeNames, name, mode);
}

FlightMode nextFlightMode(FlightMode mode) {
  switch (mode) {
    case FlightMode::kManual:
      return FlightMode::kAltitude;
    case FlightMode::kAltitude:
      return FlightMode::kPosition;
    case FlightMode::kPosition:
      return FlightMode::kManual;
  }
  return FlightMode::kManual;
}

vehicle::Command flightModeCommand(FlightMode mode, const std::array<double, 4>& s,
                                   const vehicle::Command& manual, const vehicle::VehicleState& state,
                                   const FlightModeParams& p, const vehicle::VehicleModel& model,
                                   FlightModeState& memory) {
  const auto& limits = model.limits;
  vehicle::Command c = manual;
  const bool finite = state.p_WB.allFinite() && state.v_WB_W.allFinite() && state.q_WB.coeffs().allFinite();
  if (mode == FlightMode::kManual || !finite) {
    memory.hold_z_m.reset();
    return vehicle::clampCommand(c, limits);
  }
  constexpr double kCentred = 0.05;
  const double z = state.p_WB.z(), vz = state.v_WB_W.z();
  const Eigen::Vector3d rpy = vehicle::eulerRpy(state.q_WB);
  // Climb rate: the stick's, or, centred, back to the altitude held (taken once the climb has died down, so a
  // released stick stops the vehicle instead of pulling it back to where the key came up).
  double vz_cmd = 0.0;
  if (std::abs(s[3]) > kCentred) {
    memory.hold_z_m.reset();
    vz_cmd = s[3] * p.max_climb_mps;
  } else {
    if (!memory.hold_z_m && std::abs(vz) < p.capture_climb_mps) memory.hold_z_m = z;
    if (memory.hold_z_m)
      vz_cmd = std::clamp(p.altitude_gain_per_s * (*memory.hold_z_m - z), -p.max_climb_mps, p.max_climb_mps);
  }
  const double a_z =
      std::clamp(p.climb_gain_per_s * (vz_cmd - vz), -p.max_vertical_accel_mps2, p.max_vertical_accel_mps2);
  const double tilt_cos = std::max(0.5, std::cos(rpy.x()) * std::cos(rpy.y()));
  c.thrust_n = model.mass_kg * (model.gravity_mps2 + a_z) / tilt_cos;
  if (mode == FlightMode::kPosition) {
    // Velocity in the heading frame (forward, right), against the stick's: +pitch (nose down) accelerates
    // forward, +roll (right side down) to the right.
    const double yaw = rpy.z();
    const Eigen::Vector3d& v = state.v_WB_W;
    const double v_fwd = std::cos(yaw) * v.x() + std::sin(yaw) * v.y();
    const double v_right = std::sin(yaw) * v.x() - std::cos(yaw) * v.y();
    const double lim = std::min(p.max_tilt_rad, limits.max_tilt_rad);
    c.pitch_rad = std::clamp(p.speed_gain_rad_per_mps * (s[1] * p.max_speed_mps - v_fwd), -lim, lim);
    c.roll_rad = std::clamp(p.speed_gain_rad_per_mps * (s[0] * p.max_speed_mps - v_right), -lim, lim);
  }
  return vehicle::clampCommand(c, limits);
}

}  // namespace pav::input

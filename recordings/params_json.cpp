#include "recordings/params_json.hpp"

#include <cmath>

namespace pav::recordings::detail {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace

nlohmann::json vec3Json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

void readField(ObjectReader& r, avoidance::FieldParams& f, avoidance::ConverterParams& c) {
  r.number("mu", f.mu, ">0");
  r.number("a_max", f.a_max_mps2, ">0");
  r.number("r_soi", f.r_soi_m, ">0");
  r.number("fov_h_deg", f.fov_h_deg, ">0");
  r.number("fov_v_deg", f.fov_v_deg, ">0");
  r.number("min_gap", f.min_gap_m, ">0");
  if (r.has("dynamic")) {
    bool dynamic = true;
    r.boolean("dynamic", dynamic);
    f.mode = dynamic ? avoidance::FieldMode::kDynamic : avoidance::FieldMode::kStatic;
  }
  r.vec3("f_max", c.f_max, ">0");
  r.vec3("u_max", c.u_max, ">0");
  r.number("deadband", c.deadband, ">=0");
  r.number("authority_fraction", c.authority_fraction, ">=0");
  r.vec3("pilot_range", c.pilot_range, ">0");
  validated(r.file(), "", [&] {
    avoidance::validate(f);
    avoidance::validate(c);
  });
}

nlohmann::json fieldJson(const avoidance::FieldParams& f, const avoidance::ConverterParams& c) {
  return {{"mu", f.mu},
          {"a_max", f.a_max_mps2},
          {"r_soi", f.r_soi_m},
          {"fov_h_deg", f.fov_h_deg},
          {"fov_v_deg", f.fov_v_deg},
          {"min_gap", f.min_gap_m},
          {"dynamic", f.mode == avoidance::FieldMode::kDynamic},
          {"f_max", vec3Json(c.f_max)},
          {"u_max", vec3Json(c.u_max)},
          {"deadband", c.deadband},
          {"authority_fraction", c.authority_fraction},
          {"pilot_range", vec3Json(c.pilot_range)}};
}

void readVehicle(ObjectReader& r, vehicle::VehicleModel& m) {
  r.number("mass", m.mass_kg, ">0");
  r.vec3("inertia", m.inertia_kgm2, ">0");
  r.number("arm_radius", m.arm_radius_m, ">0");
  r.number("gravity", m.gravity_mps2, ">=0");
  r.number("drag_linear", m.drag_linear_nspm, ">=0");
  r.number("drag_quadratic", m.drag_quadratic_ns2pm2, ">=0");
  r.number("rotor_time_constant", m.rotor_time_constant_s, ">=0");
  r.number("yaw_moment_per_thrust", m.yaw_moment_per_thrust_m, ">0");
  r.number("max_thrust", m.limits.max_thrust_n, ">0");
  double tilt_deg = m.limits.max_tilt_rad * kDegPerRad;
  r.number("max_tilt_deg", tilt_deg, ">0");
  if (tilt_deg >= 90.0) r.fail("max_tilt_deg", tilt_deg, "must be below 90 deg");
  m.limits.max_tilt_rad = tilt_deg / kDegPerRad;
  r.number("max_yaw_rate", m.limits.max_yaw_rate_radps, ">0");
  r.number("kp_tilt", m.gains.kp_tilt_nm_per_rad, ">=0");
  r.number("kd_tilt", m.gains.kd_tilt_nms_per_rad, ">=0");
  r.number("kp_yaw_rate", m.gains.kp_yaw_rate_nms_per_rad, ">=0");
}

nlohmann::json vehicleJson(const vehicle::VehicleModel& m) {
  return {{"mass", m.mass_kg},
          {"inertia", vec3Json(m.inertia_kgm2)},
          {"arm_radius", m.arm_radius_m},
          {"gravity", m.gravity_mps2},
          {"drag_linear", m.drag_linear_nspm},
          {"drag_quadratic", m.drag_quadratic_ns2pm2},
          {"rotor_time_constant", m.rotor_time_constant_s},
          {"yaw_moment_per_thrust", m.yaw_moment_per_thrust_m},
          {"max_thrust", m.limits.max_thrust_n},
          {"max_tilt_deg", m.limits.max_tilt_rad * kDegPerRad},
          {"max_yaw_rate", m.limits.max_yaw_rate_radps},
          {"kp_tilt", m.gains.kp_tilt_nm_per_rad},
          {"kd_tilt", m.gains.kd_tilt_nms_per_rad},
          {"kp_yaw_rate", m.gains.kp_yaw_rate_nms_per_rad}};
}

void readPilot(ObjectReader& r, input::CruisePilotParams& p) {
  std::string type = "cruise";
  r.string("type", type);
  if (type != "cruise") r.fail("type", type, "must be \"cruise\" (the only scripted pilot so far)");
  r.number("speed", p.speed_mps);
  r.number("altitude", p.altitude_m, ">0");
  r.number("lateral_y", p.lateral_y_m);
  double tilt_deg = p.max_tilt_rad * kDegPerRad;
  r.number("max_tilt_deg", tilt_deg, ">0");
  p.max_tilt_rad = tilt_deg / kDegPerRad;
  r.number("k_speed", p.k_speed_per_s, ">=0");
  r.number("k_lateral_p", p.k_lateral_per_s2, ">=0");
  r.number("k_lateral_d", p.k_lateral_per_s, ">=0");
  r.number("k_altitude_p", p.k_altitude_per_s2, ">=0");
  r.number("k_altitude_d", p.k_altitude_per_s, ">=0");
  r.number("k_heading", p.k_heading_per_s, ">=0");
  validated(r.file(), "", [&] { input::validate(p); });
}

nlohmann::json pilotJson(const input::CruisePilotParams& p) {
  return {{"type", "cruise"},
          {"speed", p.speed_mps},
          {"altitude", p.altitude_m},
          {"lateral_y", p.lateral_y_m},
          {"max_tilt_deg", p.max_tilt_rad * kDegPerRad},
          {"k_speed", p.k_speed_per_s},
          {"k_lateral_p", p.k_lateral_per_s2},
          {"k_lateral_d", p.k_lateral_per_s},
          {"k_altitude_p", p.k_altitude_per_s2},
          {"k_altitude_d", p.k_altitude_per_s},
          {"k_heading", p.k_heading_per_s}};
}

}  // namespace pav::recordings::detail

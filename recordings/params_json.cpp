#include "recordings/params_json.hpp"

#include <cmath>

namespace pav::recordings::detail {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace

nlohmann::json vec3Json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

namespace {

// Visitors of a params struct's list (avoidance/param_info.hpp): read each listed key against its range,
// write each under its key.
class ParamReader {
 public:
  explicit ParamReader(ObjectReader& r) : r_(r) {}
  void operator()(const avoidance::ParamInfo& i, double& v) {
    if (!r_.has(i.key)) return;
    const auto& j = r_.at(i.key);
    if (!j.is_number() || !i.range.contains(j.get<double>())) r_.fail(i.key, j, i.range.rule());
    v = j.get<double>();
  }
  void operator()(const avoidance::ParamInfo& i, Eigen::Vector3d& v) {
    if (!r_.has(i.key)) return;
    const auto& j = r_.at(i.key);
    if (!j.is_array() || j.size() != 3) r_.fail(i.key, j, "must be an array of 3 numbers");
    for (std::size_t k = 0; k < 3; ++k) {
      if (!j[k].is_number() || !i.range.contains(j[k].get<double>())) {
        throw ConfigError(r_.file(), r_.fieldName(i.key) + "[" + std::to_string(k) + "]", j[k].dump(),
                          i.range.rule());
      }
      v[static_cast<int>(k)] = j[k].get<double>();
    }
  }
  void operator()(const avoidance::ParamInfo& i, avoidance::FieldMode& mode) {
    if (!r_.has(i.key)) return;
    bool dynamic = true;
    r_.boolean(i.key, dynamic);
    mode = dynamic ? avoidance::FieldMode::kDynamic : avoidance::FieldMode::kStatic;
  }

 private:
  ObjectReader& r_;
};

class ParamWriter {
 public:
  explicit ParamWriter(nlohmann::json& j) : j_(j) {}
  void operator()(const avoidance::ParamInfo& i, double v) { j_[i.key] = v; }
  void operator()(const avoidance::ParamInfo& i, const Eigen::Vector3d& v) { j_[i.key] = vec3Json(v); }
  void operator()(const avoidance::ParamInfo& i, avoidance::FieldMode mode) {
    j_[i.key] = mode == avoidance::FieldMode::kDynamic;
  }

 private:
  nlohmann::json& j_;
};

}  // namespace

void readField(ObjectReader& r, avoidance::FieldParams& f, avoidance::ConverterParams& c) {
  ParamReader reader(r);
  avoidance::visitParams(f, reader);
  avoidance::visitParams(c, reader);
  validated(r.file(), "", [&] {
    avoidance::validate(f);  // the rules between members: the min_gap floor
    avoidance::validate(c);
  });
}

nlohmann::json fieldJson(const avoidance::FieldParams& f, const avoidance::ConverterParams& c) {
  nlohmann::json j = nlohmann::json::object();
  ParamWriter writer(j);
  avoidance::visitParams(f, writer);
  avoidance::visitParams(c, writer);
  return j;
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

#include "recordings/json/detail/params_json.hpp"

#include <cmath>
#include <type_traits>

#include "core/units.hpp"

namespace pav::recordings::detail {

nlohmann::json vec3Json(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

namespace {

// Visitors of a params struct's list (avoidance/param_info.hpp): read each listed key against its range,
// write each under its key.
// A member kept in radians and written in degrees (max_tilt_deg); the vehicle's list is
// vehicle::visitParams (vehicle/vehicle.hpp).
using core::Degrees;
using core::kDegPerRad;

// The range's rule with the unit: "must be in [0.001, 10000] [kg]".
std::string rule(const avoidance::ParamInfo& i) {
  return i.range.rule() + (*i.unit ? std::string(" [") + i.unit + "]" : std::string());
}

class ParamReader {
 public:
  explicit ParamReader(ObjectReader& r) : r_(r) {}
  void operator()(const avoidance::ParamInfo& i, double& v) {
    if (!r_.has(i.key)) return;
    const auto& j = r_.at(i.key);
    if (!j.is_number() || !i.range.contains(j.get<double>())) r_.fail(i.key, j, rule(i));
    v = j.get<double>();
  }
  void operator()(const avoidance::ParamInfo& i, Eigen::Vector3d& v) {
    if (!r_.has(i.key)) return;
    const auto& j = r_.at(i.key);
    if (!j.is_array() || j.size() != 3) r_.fail(i.key, j, "must be an array of 3 numbers");
    for (std::size_t k = 0; k < 3; ++k) {
      if (!j[k].is_number() || !i.range.contains(j[k].get<double>())) {
        throw ConfigError(r_.file(), r_.fieldName(i.key) + "[" + std::to_string(k) + "]",
                          detail::excerpt(j[k]), rule(i));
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
  void operator()(const avoidance::ParamInfo& i, avoidance::Switch& s) { r_.boolean(i.key, s.on); }
  void operator()(const avoidance::ParamInfo& i, Degrees<double> d) {
    // Through degrees even when the key is absent, as the reader always did: the radians keep their bits.
    double deg = d.rad * kDegPerRad;
    (*this)(i, deg);
    d.rad = deg / kDegPerRad;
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
  void operator()(const avoidance::ParamInfo& i, Degrees<const double> d) { j_[i.key] = d.rad * kDegPerRad; }
  void operator()(const avoidance::ParamInfo& i, const avoidance::Switch& s) { j_[i.key] = s.on; }

 private:
  nlohmann::json& j_;
};

class VehicleCheck : public avoidance::RangeCheck {
 public:
  VehicleCheck() : RangeCheck("vehicle") {}
  using RangeCheck::operator();
  void operator()(const avoidance::ParamInfo& i, Degrees<const double> d) const {
    RangeCheck::operator()(i, d.rad* kDegPerRad);
  }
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

namespace {
// A params struct listed with avoidance::visitParams, read from or written to its section.
template <class P>
void readListed(ObjectReader& r, P& p) {
  ParamReader reader(r);
  avoidance::visitParams(p, reader);
}
template <class P>
nlohmann::json listedJson(const P& p) {
  nlohmann::json j = nlohmann::json::object();
  ParamWriter writer(j);
  avoidance::visitParams(p, writer);
  return j;
}
}  // namespace

void readImproved(ObjectReader& r, avoidance::ImprovedParams& p) {
  readListed(r, p);
}

nlohmann::json improvedJson(const avoidance::ImprovedParams& p) {
  return listedJson(p);
}

void readFilter(ObjectReader& r, avoidance::FilterParams& p) {
  readListed(r, p);
}

nlohmann::json filterJson(const avoidance::FilterParams& p) {
  return listedJson(p);
}

void readVehicle(ObjectReader& r, vehicle::VehicleModel& m) {
  ParamReader reader(r);
  vehicle::visitParams(m, reader);
}

nlohmann::json vehicleJson(const vehicle::VehicleModel& m) {
  nlohmann::json j = nlohmann::json::object();
  ParamWriter writer(j);
  vehicle::visitParams(m, writer);
  return j;
}

void validate(const vehicle::VehicleModel& m) {
  const VehicleCheck check;
  vehicle::visitParams(m, check);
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
  // validate() says "pilot.max_tilt = ... rad"; the file has degrees under another key: name what is written.
  if (!(p.max_tilt_rad < 1.5))
    r.fail("max_tilt_deg", tilt_deg, "must be in (0, 85.94) [deg] (below 1.5 rad)");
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

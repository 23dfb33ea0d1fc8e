// Internal to recordings: the JSON form of the parameter structs, shared by
// scenarios, field cases and session headers so every file spells them alike.
#pragma once

#include <nlohmann/json.hpp>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "avoidance/filter.hpp"
#include "avoidance/improved.hpp"
#include "haptics/law.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/json/detail/json_read.hpp"
#include "recordings/scenario/scenario.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::recordings::detail {

/// Field and converter share one flat object: mu, a_max, r_soi, fov_h_deg, fov_v_deg, dynamic, min_gap,
/// f_max, u_max, deadband, authority_fraction. Validates; a bad value names the file and key.
void readField(ObjectReader& r, avoidance::FieldParams& field, avoidance::ConverterParams& converter);
nlohmann::json fieldJson(const avoidance::FieldParams& field, const avoidance::ConverterParams& converter);

/// The improved assist's parameters (the scenario's "assist" object besides "on" and "mode"); ranges checked
/// by validate(Scenario).
void readImproved(ObjectReader& r, avoidance::ImprovedParams& params);
nlohmann::json improvedJson(const avoidance::ImprovedParams& params);
/// The safety filter's parameters (the "assist" object with mode "filter").
void readFilter(ObjectReader& r, avoidance::FilterParams& params);
nlohmann::json filterJson(const avoidance::FilterParams& params);

/// The vehicle's keys, units and ranges are one list (params_json.cpp) for reading, writing and validate:
/// std::invalid_argument "vehicle.KEY = VALUE: RULE".
void readVehicle(ObjectReader& r, vehicle::VehicleModel& model);
nlohmann::json vehicleJson(const vehicle::VehicleModel& model);
void validate(const vehicle::VehicleModel& model);

void readPilot(ObjectReader& r, input::CruisePilotParams& pilot);
nlohmann::json pilotJson(const input::CruisePilotParams& pilot);

nlohmann::json vec3Json(const Eigen::Vector3d& v);

/// The scenario's haptics section (recordings/json/detail/haptics_json.cpp): law, vibration_source and the
/// numbers of haptics::visitParams, checked against their ranges; a bad value names the file and key.
void readHaptics(ObjectReader& r, haptics::HapticsParams& params);
nlohmann::json hapticsJson(const haptics::HapticsParams& params);

/// A scenario from a JSON object (a scenario file's top level, or a session header's "scenario" under
/// prefix).
Scenario scenarioFromJson(const nlohmann::json& j, const std::string& file, const std::string& prefix);

}  // namespace pav::recordings::detail

// Internal to recordings: the JSON form of a scenario's city, wind, airspace and traffic (docs/scenario.md),
// and the checks that span their keys.
#pragma once

#include <nlohmann/json.hpp>

#include "recordings/json/detail/json_read.hpp"
#include "recordings/scenario/scenario.hpp"

namespace pav::recordings::detail {

void readCity(ObjectReader& r, CitySpec& city);
nlohmann::json cityJson(const CitySpec& city);
void readWind(ObjectReader& r, WindSpec& wind);
nlohmann::json windJson(const WindSpec& wind);
void readAirspace(ObjectReader& r, AirspaceSpec& airspace);
nlohmann::json airspaceJson(const AirspaceSpec& airspace);
void readTraffic(ObjectReader& r, TrafficSpec& traffic);
nlohmann::json trafficJson(const TrafficSpec& traffic);

/// Ranges and cross-key rules of city, wind, airspace and traffic; throws std::invalid_argument
/// "FIELD = VALUE: RULE" like validate(Scenario), which calls it.
void validateUrban(const Scenario& scenario);

}  // namespace pav::recordings::detail

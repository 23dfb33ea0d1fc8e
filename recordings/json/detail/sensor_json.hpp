// Internal to recordings: the JSON form of a scenario's sensor, scene and
// moving-obstacle keys (docs/vision.md).
#pragma once

#include <nlohmann/json.hpp>

#include "recordings/json/detail/json_read.hpp"
#include "recordings/scenario/scenario.hpp"

namespace pav::recordings::detail {

/// Reads the "sensor" object. Validates; a bad value names the file and key.
void readSensor(ObjectReader& r, SensorSpec& sensor);
nlohmann::json sensorJson(const SensorSpec& sensor);

void readScene(ObjectReader& r, SceneSpec& scene);
nlohmann::json sceneJson(const SceneSpec& scene);

/// The keys of an obstacle beyond the box: shape, texture, albedo, velocity, waypoints, loop.
void readObstacleLook(ObjectReader& r, ObstacleSpec& obstacle);
void addObstacleLook(const ObstacleSpec& obstacle, nlohmann::json& j);

}  // namespace pav::recordings::detail

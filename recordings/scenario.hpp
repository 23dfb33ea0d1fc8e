// A scenario: the world, the vehicle, the field, the pilot and the clock of a
// session, as read from assets/scenarios/*.json and written back, fully
// resolved, into every session header. Format: docs/scenario.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/cruise_pilot.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::recordings {

/// A box obstacle and the points the "points" sensor samples on it.
struct ObstacleSpec {
  enum class Sampling { kVolume, kSurface };
  int id = 1;
  Eigen::Vector3d center_W = Eigen::Vector3d(10.0, 0.0, 1.0);
  Eigen::Vector3d size_m = Eigen::Vector3d(2.0, 2.0, 2.0);
  int n_points = 500;
  Sampling sampling = Sampling::kVolume;
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::uint64_t seed = 1;
  double duration_s = 30.0;
  int physics_hz = 1000;  // ODE step
  int control_hz = 200;   // pilot, field, converter, recording
  vehicle::VehicleModel vehicle;
  Eigen::Vector3d initial_position_W = Eigen::Vector3d(0.0, 0.0, 1.5);
  Eigen::Vector3d initial_velocity_W = Eigen::Vector3d(2.0, 0.0, 0.0);
  avoidance::FieldParams field;
  avoidance::ConverterParams converter;
  bool assist = true;  // avoidance correction added to the pilot's command
  std::vector<ObstacleSpec> obstacles;
  input::CruisePilotParams pilot;
};

/// Reads and validates a scenario file. Missing keys keep the defaults above
/// (the paper's simulation values); unknown keys, wrong types, out-of-range
/// or non-finite values throw ConfigError naming file, field and value.
Scenario loadScenario(const std::string& path);

/// The scenario with "path.to.key=value" overrides applied (value read as JSON, else as a string), then
/// validated like a file: an unknown key or a bad value throws ConfigError naming the override.
Scenario applyOverrides(const Scenario& scenario, const std::vector<std::string>& overrides);

/// The fully resolved scenario as JSON text (what a session header holds).
std::string scenarioJson(const Scenario& scenario);

}  // namespace pav::recordings

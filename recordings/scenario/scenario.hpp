// A scenario: the world, the vehicle, the field, the pilot and the clock of a
// session, as read from assets/scenarios/*.json and written back, fully
// resolved, into every session header (the file format: recordings/json/scenario_file.hpp,
// docs/scenario.md). Types and pure helpers only: no JSON, no file I/O.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "avoidance/camera.hpp"
#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "avoidance/filter.hpp"
#include "avoidance/improved.hpp"
#include "avoidance/perception_params.hpp"
#include "haptics/law.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/scenario/urban.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::recordings {

/// A point of a moving obstacle's path: where its centre is at time t.
struct Waypoint {
  double t_s = 0.0;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
};

/// A box obstacle (or a person-sized figure inside a box) and the points the "points" sensor samples on it.
struct ObstacleSpec {
  enum class Sampling { kVolume, kSurface };
  enum class Shape { kBox, kFigure };  // figure: head, torso, arms and legs filling size (docs/vision.md)
  int id = 1;
  Shape shape = Shape::kBox;
  Eigen::Vector3d center_W = Eigen::Vector3d(10.0, 0.0, 1.0);
  Eigen::Vector3d size_m = Eigen::Vector3d(2.0, 2.0, 2.0);
  int n_points = 500;
  Sampling sampling = Sampling::kVolume;
  bool textured = true;  // false: a plain facade, what block matching cannot see
  double albedo = 0.75;  // grey level of its surfaces in [0, 1]
  // Motion: a constant velocity, or a piecewise-linear path (then velocity is ignored). Moving obstacles are
  // rendered, sensed and collided with (kinematic bodies in ODE: they push the vehicle, it cannot push them).
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  std::vector<Waypoint> waypoints;  // t strictly increasing; held before the first and after the last
  bool loop = false;                // repeat the path with period t_last - t_first
  bool moving() const { return !waypoints.empty() || !velocity_W.isZero(0.0); }
};

/// The sensor feeding the field (docs/vision.md).
struct SensorSpec {
  enum class Type { kPoints, kStereo, kDepth };
  Type type = Type::kPoints;
  double rate_hz = 0.0;                 // captures per second; 0: one fresh capture every control tick
  double latency_s = 0.0;               // capture to delivery
  double max_age_s = 0.5;               // a newest cloud older than this is no data (sensor_stale)
  avoidance::StereoRig rig;             // camera, baseline, left camera's pose in the body frame
  double near_m = 0.05, far_m = 200.0;  // render clip planes
  avoidance::MatcherParams matcher;
  avoidance::CloudFilterParams filter;
  // Depth camera noise: sigma = noise_sigma + noise_quadratic z^2 (m), and the fraction of pixels dropped.
  double noise_sigma_m = 0.0, noise_quadratic_per_m = 0.0, dropout = 0.0;
  bool true_velocities = false;  // per-point velocities from the object-id pass (dynamic field on movers)
  // Stereo cameras' read noise: Gaussian, sigma in grey levels of 255, per pixel, eye and capture; 0 = ideal.
  double image_noise_sigma = 0.0;
  // Timed sensors: move a delivered cloud from the body frame of its capture into the body frame of now, with
  // the vehicle's true motion in between (ideal odometry). Off: the cloud is as old as its capture (the
  // paper).
  bool motion_compensation = false;
};

/// How the world looks to the cameras.
struct SceneSpec {
  enum class Ground { kTextured, kPlain, kNone };
  Ground ground = Ground::kTextured;
  double sky_grey = 0.78;
  double texture_tile_m = 8.0;  // world size of one repeat of the procedural texture
};

/// The longest session a scenario or --duration may ask for: a day (17 M frames at 200 Hz). Beyond it the
/// tick counts and the frame buffer stop being sensible; a longer study is several sessions.
inline constexpr double kMaxDuration_s = 86400.0;

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  std::string trains;  // what it trains, one line (`pavtrainer scenarios`); written only when set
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
  // "assist": true | false, or {"on": ..., "mode": "paper" | "improved" | "filter", that mode's keys}: the
  // paper's field exactly (the default), the improved assist (avoidance/improved.hpp) or the safety filter
  // (avoidance/filter.hpp); docs/field.md.
  avoidance::AssistMode assist_mode = avoidance::AssistMode::kPaper;
  avoidance::ImprovedParams improved;
  avoidance::FilterParams filter;  // assist.mode = filter: the safety filter (avoidance/filter.hpp)
  std::vector<ObstacleSpec> obstacles;
  input::CruisePilotParams pilot;
  SensorSpec sensor;
  SceneSpec scene;
  haptics::HapticsParams haptics;  // the haptic cue law and its shaping (haptics/README.md); default off
  CitySpec city;                   // buildings; each key below is written only when not empty
  WindSpec wind;                   // mean wind and gusts on the vehicle
  AirspaceSpec airspace;           // airways, layers, gates, geofences, separation minima
  TrafficSpec traffic;             // other PAVs
};

/// The safety filter's margin for this scenario [m]: assist.margin, or the coverage radius of the city's
/// lattice (city.points.spacing / sqrt 2: every spot of a face lies within it of a sample) where that is
/// larger, so that no spot between samples can reach the hull while every sample stays beyond the margin.
double filterMargin_m(const Scenario& scenario);
/// For assist.mode = filter: a warning naming city.points.spacing when the lattice is coarser than
/// assist.margin covers (the filter then keeps the larger margin); empty otherwise.
std::string filterSpacingWarning(const Scenario& scenario);

/// "points", "stereo" or "depth".
std::string sensorTypeName(SensorSpec::Type type);

}  // namespace pav::recordings

// The urban-airspace parts of a scenario: the city (explicit buildings and a procedural grid of
// blocks), the wind (a mean and seeded gusts), the airspace (airways with altitude layers by heading, gates,
// geofences, separation minima) and traffic (other PAVs along routes). Format and ranges: docs/scenario.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace pav::recordings {

/// A building: a prism from base to top (m above the ground) over an axis-aligned rectangle (center, size),
/// or over a footprint polygon (a simple polygon, x-y, either winding; center and size are then its bounding
/// rectangle).
struct BuildingSpec {
  int id = 1000;  // what contacts and collisions name; unique among obstacles and buildings
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d(20.0, 20.0);
  double base_m = 0.0, top_m = 30.0;
  std::vector<Eigen::Vector2d> footprint_W;  // empty: the rectangle
  bool prism() const { return !footprint_W.empty(); }
};

/// How the procedural grid draws building heights.
struct HeightDistribution {
  enum class Kind { kUniform, kLognormal };
  Kind kind = Kind::kUniform;
  double min_m = 10.0, max_m = 60.0;  // uniform: the range; lognormal: clamped to it
  double median_m = 25.0;             // lognormal: exp(mu)
  double sigma = 0.5;                 // lognormal: sd of ln(height)
};

/// A procedural downtown: blocks_x by blocks_y blocks of block_m, streets of street_m between them, one
/// building per block filling it (a block left empty with probability vacancy), heights drawn from height.
/// Block (i, j) covers origin + (i, j) * (block + street) to that plus block: nothing stands in a street.
struct CityGridSpec {
  int blocks_x = 0, blocks_y = 0;  // 0: no grid
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();
  Eigen::Vector2d block_m = Eigen::Vector2d(40.0, 40.0);
  double street_m = 20.0;
  HeightDistribution height;
  std::uint64_t seed = 1;  // its own seed: the same city under any scenario seed
  double vacancy = 0.0;    // probability a block has no building (a plaza)
  int first_id = 100000;   // ids first_id, first_id + 1, ... in block order (x fastest)
  bool enabled() const { return blocks_x > 0 && blocks_y > 0; }
};

struct CitySpec {
  std::vector<BuildingSpec> buildings;
  CityGridSpec grid;
  bool textured = true;  // facades carry the procedural texture (what block matching needs)
  double albedo = 0.6;
  // The points sensor samples each face on a lattice of this spacing, within range of the vehicle (points
  // beyond the field's sphere of influence give no force, so range >= field.r_soi is required). The default
  // meets the safety filter's assumption: a lattice of spacing s leaves every spot of a face within s / sqrt
  // 2 of a sample, and the filter's default margin (0.3 m) covers s <= 0.42 m (docs/field.md).
  double point_spacing_m = 0.4;
  double point_range_m = 15.0;
  bool empty() const { return buildings.empty() && !grid.enabled(); }
};

/// A mean wind and gusts acting on the vehicle as drag from its air-relative velocity (docs/scenario.md).
/// Gusts: each axis a first-order Gauss-Markov process, the Dryden longitudinal spectrum
/// Phi(omega) = sigma^2 (2 L / (pi V)) / (1 + (L omega / V)^2), V = max(|mean|, 1 m/s); intensities and
/// scale lengths from MIL-F-8785C's low-altitude model at altitude_m for the wind w20_mps at 6 m (20 ft),
/// unless given explicitly.
struct WindSpec {
  Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();
  bool gusts = false;
  double w20_mps = 0.0;      // MIL-F-8785C: wind speed at 20 ft; sigma_w = 0.1 w20
  double altitude_m = 10.0;  // where the low-altitude formulas are evaluated
  Eigen::Vector3d sigma_mps = Eigen::Vector3d::Constant(-1.0);  // explicit; < 0: from w20 and altitude
  Eigen::Vector3d length_m = Eigen::Vector3d::Constant(-1.0);   // explicit; < 0: from altitude
  std::uint64_t seed = 0;                                       // mixed with the scenario's seed
  bool enabled() const { return gusts || !mean_W.isZero(0.0); }
};

/// An altitude layer: the band of altitudes reserved for headings in [from, to) (degrees, compass: 0 = north
/// = +y, 90 = east = +x; the band may wrap through 360).
struct AltitudeLayer {
  double heading_from_deg = 0.0, heading_to_deg = 360.0;
  double floor_m = 0.0, ceiling_m = 1e5;
};

/// A 3-D corridor along a polyline: within half_width of it horizontally, between floor and ceiling (and,
/// when the airspace has layers, within the layer of the direction flown along it).
struct AirwaySpec {
  std::string name = "airway";
  std::vector<Eigen::Vector2d> polyline_W;  // at least two points
  double half_width_m = 10.0;
  double floor_m = 20.0, ceiling_m = 60.0;
  bool two_way = true;           // one-way: only along the polyline's direction
  double speed_limit_mps = 0.0;  // 0: none
};

/// A gate of the route: a rectangle of size (width, height) centred at center, its normal along heading (the
/// direction it is to be flown through, compass degrees), passed in order.
struct GateSpec {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d(10.0, 6.0);
  double heading_deg = 90.0;
  int order = 1;  // 1, 2, ...: unique
};

/// A no-fly volume: a polygon (x-y, counter-clockwise or not), floor to ceiling, active in [from, until).
struct GeofenceSpec {
  std::string name = "geofence";
  std::vector<Eigen::Vector2d> polygon_W;  // at least three vertices
  double floor_m = 0.0, ceiling_m = 1e5;
  double active_from_s = 0.0, active_until_s = 1e9;
};

/// The protected zone around each PAV: a loss of separation is closer than both minima at once.
struct SeparationSpec {
  double horizontal_m = 15.0, vertical_m = 7.5;
  double lookahead_s = 10.0;  // conflicts: a loss predicted within this time on straight lines
};

/// A take-off and landing pad (a vertiport's): a rectangle of size (along heading, across) centred at
/// center, whose z is the pad's surface (0 on the ground; a roof's top on a building). A mark on a surface,
/// not an obstacle: a raised pad stands on a building of the city.
struct VertiportSpec {
  std::string name = "pad";
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d size_m = Eigen::Vector2d(10.0, 10.0);
  double heading_deg = 0.0;  // compass: the pad's long side (size[0]) points this way
};

/// When the vehicle is on a pad, at rest, and how hard it may touch down (docs/airspace.md, "Vertiports").
struct LandingSpec {
  double rest_height_m = 0.5;      // the vehicle's centre at most this far above the pad's surface: on it
  double rest_speed_mps = 0.3;     // slower than this (3-D) ...
  double rest_time_s = 1.0;        // ... on the pad for this long: at rest (landed)
  double approach_height_m = 3.0;  // the touchdown speed: the fastest descent below this over the pad
  double max_touchdown_mps = 1.0;  // faster than this: a hard landing, not a landing
};

struct AirspaceSpec {
  std::vector<AirwaySpec> airways;
  std::vector<AltitudeLayer> layers;  // empty: the airways' floor and ceiling alone
  std::vector<GateSpec> gates;
  std::vector<GeofenceSpec> geofences;
  SeparationSpec separation;
  std::vector<Eigen::Vector3d> route_W;  // the task's ideal route (gates lie on it); empty: start + gates
  std::vector<VertiportSpec> vertiports;
  std::string origin, destination;  // the vertiports the route starts from and ends at ("": none)
  LandingSpec landing;
  bool empty() const {
    return airways.empty() && gates.empty() && geofences.empty() && layers.empty() && route_W.empty() &&
           vertiports.empty();
  }
};

/// How a traffic PAV turns at an inner waypoint of its route (recordings/scenario/traffic_path.hpp): sharp
/// (the legs meet at the point, the velocity jumps: the older scenarios' motion), fly-by (an arc tangent to
/// both legs, anticipated: it cuts the corner and never reaches the point) or fly-over (over the point, then
/// an arc past it, an intercept and an arc back onto the next leg).
enum class Turn { kSharp, kFlyBy, kFlyOver };

/// A waypoint of a traffic PAV's route: where, the speed on the leg that ends here, and the turn made here.
struct RoutePoint {
  RoutePoint() = default;
  RoutePoint(const Eigen::Vector3d& p, double speed, Turn t = Turn::kSharp)
      : p_W(p), speed_mps(speed), turn(t) {}
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double speed_mps = 5.0;
  Turn turn = Turn::kSharp;  // ignored at the first and last point
};

/// Another PAV: spawns at spawn_t at its first waypoint, flies its legs at their speeds joined by each
/// waypoint's turn, vanishes after the last. A moving obstacle while it flies.
struct TrafficPavSpec {
  int id = 50000;
  double spawn_t_s = 0.0;
  std::vector<RoutePoint> route;  // at least two points
  Eigen::Vector3d size_m = Eigen::Vector3d(1.2, 1.2, 0.5);
  int points = 80;  // sampled on its surface for the points sensor
  // The turn radius (fly-by, fly-over): the larger of v^2 / (g tan(max_bank)) and v / max_turn_rate, at the
  // faster of the two legs' speeds.
  double max_bank_deg = 30.0;
  double max_turn_rate_deg_s = 45.0;
};

/// Traffic along an airway, drawn from the seed: count PAVs entering at one end every interval (+- jitter),
/// at speed (+- speed_jitter), at the altitude of the layer of their heading (or the corridor's middle).
struct TrafficFlowSpec {
  std::string airway;
  bool reverse = false;  // fly the polyline from its last point (two-way airways)
  int count = 0;
  double first_t_s = 0.0, interval_s = 20.0, jitter_s = 0.0;
  double speed_mps = 8.0, speed_jitter_mps = 0.0;
  int first_id = 60000;
  Turn turn = Turn::kSharp;  // at the airway's inner vertices (with the PAVs' default bank and turn rate)
};

struct TrafficSpec {
  std::vector<TrafficPavSpec> pavs;
  std::vector<TrafficFlowSpec> flows;
  std::uint64_t seed = 0;  // mixed with the scenario's seed
  bool empty() const { return pavs.empty() && flows.empty(); }
};

}  // namespace pav::recordings

// The path a traffic PAV flies: its route's legs joined by sharp, fly-by or fly-over turns, as an
// analytic function of time. Straight pieces and circular arcs in plan, the altitude along each piece (linear
// on a straight one, a cubic Hermite on an arc matching the slopes of the pieces it joins), the speed ramped
// at constant tangential acceleration over an arc: position and velocity are continuous through every fly-by
// and fly-over turn. Geometry and the turn radius: docs/airspace.md#turns.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "recordings/scenario/urban.hpp"

namespace pav::recordings {

/// One piece of a path: a 3-D segment (parametrised by 3-D distance), or a plan arc about centre_W of radius
/// r from angle th0 (of the radius vector, from +x) sweeping dth (> 0 counter-clockwise), parametrised by
/// plan arc length, with the altitude a cubic Hermite in it from z0 (slope m0 = dz/ds) to z1 (slope m1). The
/// speed (3-D on a segment, plan on an arc) goes from v0 to v1 at constant tangential acceleration.
struct PathPiece {
  bool arc = false;
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero(), b_W = Eigen::Vector3d::Zero();  // a segment's ends
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  double r = 0.0, th0 = 0.0, dth = 0.0;
  double z0 = 0.0, z1 = 0.0, m0 = 0.0, m1 = 0.0;
  double length = 0.0;  // segment: 3-D; arc: plan
  double v0 = 0.0, v1 = 0.0;
  double t0_s = 0.0, duration_s = 0.0;
};

/// A PAV's path from its spawn to the end of its route.
struct TrafficPath {
  std::vector<PathPiece> pieces;
  double t_begin_s = 0.0, t_end_s = 0.0;
  double max_speed_mps = 0.0;  // an upper bound of the 3-D speed anywhere on it
};

struct PathSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

/// The radius of a turn at speed v: the larger of the bank limit's v^2 / (g tan(bank)) (a coordinated turn)
/// and the turn-rate limit's v / rate.
double turnRadius(double speed_mps, double max_bank_deg, double max_turn_rate_deg_s, double gravity_mps2);

/// True when a route has a fly-by or fly-over turn at an inner point (else it flies the sharp-cornered legs
/// of the older scenarios, a piecewise-linear motion).
bool hasTurns(const TrafficPavSpec& pav);

/// The path of a PAV. Throws std::invalid_argument "FIELD = VALUE: RULE" (field under `field`, e.g.
/// "traffic.pavs[2]") when a turn cannot be flown: a vertical leg next to it, a fly-by of a reversal
/// (>= 179 deg), legs too short for the turns at their ends at that radius.
TrafficPath trafficPath(const TrafficPavSpec& pav, const std::string& field, double gravity_mps2 = 9.80665);

/// Where the path is at t (clamped to its ends; velocity zero outside [t_begin, t_end)).
PathSample pathAt(const TrafficPath& path, double t_s);

/// The box (lo, hi) of the path's positions over [from, until] (clamped to the path's span).
void pathBox(const TrafficPath& path, double from_s, double until_s, Eigen::Vector3d& lo,
             Eigen::Vector3d& hi);

}  // namespace pav::recordings

// The airspace the airspace tests fly through: one east-west airway along y = 0 (two-way, 20-40 m, 10 m/s),
// two gates on it and a geofence square north of it, at a 100 Hz control rate; each test adds what it needs.
#pragma once

#include <Eigen/Core>

#include "recordings/scenario/scenario.hpp"

namespace pav::test {

inline recordings::Scenario corridorScenario() {
  recordings::Scenario sc;
  sc.control_hz = 100;
  recordings::AirwaySpec w;
  w.name = "E";
  w.polyline_W = {{0.0, 0.0}, {200.0, 0.0}};
  w.half_width_m = 5.0;
  w.floor_m = 20.0;
  w.ceiling_m = 40.0;
  w.speed_limit_mps = 10.0;
  sc.airspace.airways.push_back(w);
  sc.airspace.gates = {{Eigen::Vector3d(50, 0, 25), Eigen::Vector2d(6, 4), 90.0, 1},
                       {Eigen::Vector3d(150, 0, 25), Eigen::Vector2d(6, 4), 90.0, 2}};
  recordings::GeofenceSpec g;
  g.polygon_W = {{80, 10}, {120, 10}, {120, 50}, {80, 50}};
  g.ceiling_m = 100.0;
  sc.airspace.geofences.push_back(g);
  return sc;
}

}  // namespace pav::test

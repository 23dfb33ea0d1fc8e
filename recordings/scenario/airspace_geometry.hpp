// The airspace of a scenario as geometry: corridor containment with heading layers, gate crossings, geofence
// depth, the vertiport under a position. The world, the live monitor (trainer/session/airspace_monitor.hpp)
// and the metrics from frames (recordings/analysis/airspace_metrics.hpp) use the same functions, so a
// recovered journal gets the same numbers as the live run. Definitions: docs/metrics.md. Pure: no I/O.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recordings/scenario/scenario.hpp"

namespace pav::recordings {

/// Compass heading of a horizontal direction, degrees in [0, 360): 0 = north (+y), 90 = east (+x).
double compassHeadingDeg(const Eigen::Vector2d& d_W);
/// Whether a heading lies in the band [from, to), the band wrapping through 360 when from > to.
bool inHeadingBand(double heading_deg, double from_deg, double to_deg);

/// Where a position is relative to one airway.
struct CorridorFix {
  double deviation_m = 0.0;  // distance outside the corridor (0 inside): lateral and vertical excess combined
  double lateral_m = 0.0;    // horizontal distance from the centreline
  double floor_m = 0.0, ceiling_m = 0.0;  // the band that applies (the layer of the direction flown)
  bool wrong_way = false;                 // one-way airway flown against its direction
};

/// The corridor fix of p_W moving at v_W: the nearest segment; its band is the airway's floor to ceiling cut
/// to the layer of the direction flown along it (two-way: the sign of v along the segment; below 0.5 m/s
/// along it, the direction whose band is nearer).
CorridorFix corridorFix(const AirwaySpec& airway, std::span<const AltitudeLayer> layers,
                        const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

/// The nearest airway's fix (index -1 and deviation +inf without airways).
struct AirspaceFix {
  int airway = -1;
  CorridorFix fix;
};
AirspaceFix airspaceFix(const AirspaceSpec& airspace, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

/// A crossing of a gate's plane in its direction between two positions.
struct GateCrossing {
  bool crossed = false;                      // the plane, in the gate's direction
  bool inside = false;                       // through the rectangle
  double lateral_m = 0.0, vertical_m = 0.0;  // of the crossing point from the gate's centre
  double fraction = 0.0;                     // where between the two positions (0..1)
};
GateCrossing gateCrossing(const GateSpec& gate, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W);

/// How deep p_W is inside a geofence active at t (0: outside or inactive): the least of the horizontal
/// distance to its boundary and the distances to its floor and ceiling.
double geofenceDepth(const GeofenceSpec& fence, const Eigen::Vector3d& p_W, double t_s);

/// The vertiport p_W is over: the first in the list whose rectangle holds p's x-y, with p no more than
/// approach_height above its surface nor more than rest_height below it; -1 for none. height_m: p.z above the
/// pad's surface.
int padAt(const AirspaceSpec& airspace, const Eigen::Vector3d& p_W, double* height_m = nullptr);

/// The gates in the order they are to be flown.
std::vector<GateSpec> gatesInOrder(const AirspaceSpec& airspace);

}  // namespace pav::recordings

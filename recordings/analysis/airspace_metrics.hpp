// The per-session airspace metrics computed from frames and the scenario alone, so a recovered journal gets
// the same numbers as the live run, and the vertiport events frame by frame (the monitor live, the metrics
// from the frames: the same rules). Definitions: docs/metrics.md. Pure: no I/O.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recordings/scenario/airspace_geometry.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"

namespace pav::recordings {

/// A vertiport event (docs/airspace.md): takeoff, landed or hard_landing (recordings::events).
struct PadEvent {
  const char* type = nullptr;
  int pad = -1;                // index into AirspaceSpec::vertiports
  double touchdown_mps = 0.0;  // landed, hard_landing: the fastest descent over the pad below approach_height
  double offset_m = 0.0;       // landed, hard_landing: horizontal distance from the pad's centre at rest
  std::string detail;
};

/// Takes-off and landings, frame by frame (the monitor live, the metrics from the frames: the same rules).
/// On a pad: padAt with height at most landing.rest_height. At rest: on one pad and slower than rest_speed
/// for rest_time (counted in frames of dt). A vehicle at rest on a pad in the first frame starts there
/// (no event); leaving the pad it rests on is a takeoff; coming to rest on a pad after flying is a landing,
/// `landed` when the touchdown speed is at most max_touchdown_speed, else `hard_landing`.
class PadTracker {
 public:
  PadTracker(const AirspaceSpec& airspace, double dt_s);
  std::optional<PadEvent> update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);
  int restingPad() const { return resting_; }

 private:
  const AirspaceSpec* airspace_;
  double dt_s_;
  bool first_ = true;
  int resting_ = -1;    // the pad the vehicle rests on (-1: flying)
  int approach_ = -1;   // the pad it is over, below approach_height
  int still_pad_ = -1;  // the pad it has been on and slow over the last still_s_
  double still_s_ = 0.0;
  double descent_mps_ = 0.0;  // fastest descent over approach_ since it came over it
};

/// The airspace metrics of one session (docs/metrics.md). Empty values: not defined for the session.
struct AirspaceMetrics {
  bool has_airspace = false;
  // Which parts the scenario has (a part it lacks leaves its metrics undefined in analyze's outputs).
  bool has_airways = false, has_geofences = false, has_traffic = false;
  // Airways: distance outside the corridor from the first frame inside one on.
  std::optional<double> airway_deviation_rms_m, airway_deviation_max_m;
  double time_outside_airway_s = 0.0;
  int airway_exits = 0, wrong_way_episodes = 0, speeding_episodes = 0;
  // Gates.
  int gates = 0, gates_passed = 0, gates_missed = 0, gates_in_order = 0;
  // Geofences.
  int geofence_violations = 0;
  double geofence_time_s = 0.0, geofence_max_depth_m = 0.0;
  // Route: start to the last gate passed.
  std::optional<double> route_flown_m, route_ideal_m, route_efficiency;  // efficiency = ideal / flown
  std::optional<double> route_time_s, route_ideal_time_s;  // ideal time at the airways' lowest speed limit
  // Traffic (frames' "traffic.*" fields): losses of separation.
  int los_count = 0;
  double los_time_s = 0.0;
  std::optional<double> min_traffic_separation_m, max_intrusion;  // intrusion in [0, 1]
  int conflicts = 0;  // predicted losses within the look-ahead (episodes)
  // Vertiports (defined with a destination): landed on it (a `landed` event there), and of the last rest on
  // it (landed or hard), the touchdown speed and the distance from its centre; the first takeoff's time.
  bool has_vertiports = false;
  std::optional<double> landed_on_destination;  // 1 or 0; none without a destination
  std::optional<double> touchdown_speed_mps, landing_offset_m, takeoff_time_s;
  int landings = 0, hard_landings = 0, takeoffs = 0;
};

AirspaceMetrics computeAirspaceMetrics(const Scenario& scenario, std::span<const Frame> frames,
                                       std::span<const Event> events);

}  // namespace pav::recordings

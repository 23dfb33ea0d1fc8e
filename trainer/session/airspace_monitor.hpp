// The airspace checks of a session: a component that, at every control tick, finds the vehicle against the
// scenario's airways (with their heading layers), gates, geofences and traffic, records per-frame fields and
// emits the airspace events (recordings::events: gate, gate_missed, airway_enter, airway_exit, geofence,
// geofence_exit, wrong_way, speeding, los_start, los_end, conflict, takeoff, landed,
// hard_landing). scenarioComponents() adds it to every
// session whose scenario has an airspace or traffic, so fly, replay, tests and benchmarks all record the
// same.
#pragma once

#include <cstdint>
#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "trainer/session/component.hpp"

namespace pav::trainer {

/// Whether a scenario gets the monitor (an airspace or traffic).
bool hasAirspace(const recordings::Scenario& scenario);

class AirspaceMonitor final : public SessionComponent {
 public:
  /// The scenario and world must outlive the monitor.
  AirspaceMonitor(const recordings::Scenario& scenario, const World& world);
  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;

 private:
  void checkAirways(const TickContext& ctx, recordings::Frame& f, EventSink& events);
  void checkGates(const TickContext& ctx, EventSink& events);
  void checkGeofences(const TickContext& ctx, recordings::Frame& f, EventSink& events);
  void checkTraffic(const TickContext& ctx, recordings::Frame& f, EventSink& events);
  void checkPads(const TickContext& ctx, EventSink& events);

  const recordings::Scenario& scenario_;
  const World& world_;
  std::vector<recordings::GateSpec> gates_;
  enum class GateState { kPending, kMissed, kPassed };
  std::vector<GateState> gate_state_;
  Eigen::Vector3d last_p_W_ = Eigen::Vector3d::Zero();
  bool first_ = true, in_airway_ = false, wrong_way_ = false, speeding_ = false;
  std::vector<bool> in_fence_;
  std::vector<bool> in_los_, in_conflict_;  // per traffic PAV
  std::vector<std::uint32_t> near_;         // the PAVs looked at this tick (objects, ascending)
  std::vector<std::uint32_t> flagged_;      // those in a loss or a conflict after the last tick
  recordings::PadTracker pads_;             // takeoffs and landings on the vertiports
};

}  // namespace pav::trainer

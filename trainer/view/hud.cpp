#include "trainer/view/hud.hpp"

namespace pav::trainer {

ViewMode nextView(ViewMode mode) {
  switch (mode) {
    case ViewMode::kChase:
      return ViewMode::kFirstPerson;
    case ViewMode::kFirstPerson:
      return ViewMode::kTopDown;
    case ViewMode::kTopDown:
      return ViewMode::kChase;
  }
  return ViewMode::kChase;
}

const char* viewName(ViewMode mode) {
  switch (mode) {
    case ViewMode::kChase:
      return "chase";
    case ViewMode::kFirstPerson:
      return "first person";
    case ViewMode::kTopDown:
      return "top-down";
  }
  return "chase";
}

HudTracker::HudTracker(const recordings::Scenario& sc) : r_soi_m_(sc.field.r_soi_m) {
  state_.assist_on = sc.assist;
  state_.haptics_available = sc.haptics.law != haptics::Law::kOff;
}

void HudTracker::control(const TickData& d, const recordings::Frame& f) {
  state_.frame = f;
  state_.soi_B.clear();
  constexpr std::size_t kMaxPoints = 4000;
  const double r2 = r_soi_m_ * r_soi_m_;
  if (d.reading.valid) {
    for (const auto& p : d.reading.points_B) {
      if (state_.soi_B.size() >= kMaxPoints) break;
      if (p.allFinite() && p.squaredNorm() <= r2) state_.soi_B.push_back(p.cast<double>());
    }
  }
  state_.pad_unplugged = !f.pilot_connected;
}

void HudTracker::event(const recordings::Event& e) {
  namespace ev = recordings::events;
  const std::string& t = e.type;
  if (t == ev::kCollision || t == ev::kGroundContact) state_.collision_until_s = e.t_s + 2.0;
  if (t == ev::kGeofence) state_.in_geofence = true;
  if (t == ev::kGeofenceExit) state_.in_geofence = false;
  if (t == ev::kLosStart) state_.in_los = true;
  if (t == ev::kLosEnd) state_.in_los = false;
  if (t == ev::kSensorStale || t == ev::kFault) state_.sensor_stale = true;
  if (t == ev::kSensorFresh) state_.sensor_stale = false;
  if (t == ev::kGate || t == ev::kGateMissed) ++state_.next_gate;
  if (t == ev::kAssistOn) state_.assist_on = true;
  if (t == ev::kAssistOff) state_.assist_on = false;
  if (t == ev::kVehicleReset) {
    state_.collision_until_s = -1.0;
  }
}

}  // namespace pav::trainer

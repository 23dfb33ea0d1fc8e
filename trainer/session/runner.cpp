#include "trainer/session/runner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/scenario_components.hpp"

namespace pav::trainer {
namespace {

namespace ev = recordings::events;

/// A latch that turns on at once and off only after `hold` updates in a row without the condition: the SOI's
/// events with hysteresis (docs/runner.md), so a point flickering at its edge is one soi_enter, not a
/// chatter of enter/exit pairs milliseconds apart.
struct HoldLatch {
  bool on = false;
  std::int64_t hold = 0, off_for = 0;
  bool update(bool now) {
    if (now) {
      off_for = 0;
      if (on) return false;
      on = true;
      return true;
    }
    if (!on || ++off_for < hold) return false;
    on = false;
    off_for = 0;
    return true;
  }
};
constexpr double kSoiExitHold_s = 0.25;  // the SOI empty this long before soi_exit

/// The session's mutable state across ticks (the "data" half of model/data; the scenario is the model).
struct SessionState {
  HoldLatch in_soi;
  Latch cloud_nonfinite;
  bool sensor_usable = true;
  bool pilot_connected = true;
  bool assist = true;         // the scenario's, then as toggled (TickRequests)
  Eigen::Vector3d hold_W;     // where to hover while the pilot's input is lost: where it was lost
  std::vector<int> touching;  // obstacle ids in contact after the last step (kGroundId for the ground)
  vehicle::Command total;     // held over the physics steps until the next control tick
  bool impact_seen = false;   // --end-on-collision: an impact ends the session at the next control tick
};

/// Events at a tick: into the session, then to every component.
class SessionEvents final : public EventSink {
 public:
  SessionEvents(recordings::Session& session, std::span<SessionComponent* const> components)
      : session_(session), components_(components) {}
  void at(std::int64_t tick, double t_s) {
    tick_ = tick;
    t_s_ = t_s;
  }
  void emit(const std::string& type, const std::string& detail) override {
    push({tick_, t_s_, type, detail});
  }
  void push(recordings::Event e) {
    session_.events.push_back(std::move(e));
    for (auto* c : components_) c->onEvent(session_.events.back());
  }

 private:
  recordings::Session& session_;
  std::span<SessionComponent* const> components_;
  std::int64_t tick_ = 0;
  double t_s_ = 0.0;
};

// A flight-mode switch asked at this tick, applied to the pilot and recorded (nothing for a pilot without
// modes, or a switch to the mode it flies).
void switchFlightMode(input::Pilot& pilot, const TickRequests& rq, EventSink& events) {
  if (!rq.flight_mode && !rq.next_flight_mode) return;
  const auto now = pilot.flightMode();
  if (!now) return;
  const input::FlightMode to = rq.flight_mode ? *rq.flight_mode : input::nextFlightMode(*now);
  if (to == *now || !pilot.setFlightMode(to)) return;
  events.emit(ev::kFlightMode,
              std::string(input::flightModeName(to)) + " (from " + input::flightModeName(*now) + ")");
}

/// How the tick loop ended.
enum class End { kRunning, kCompleted, kCrashed, kAborted, kByPilot };

/// The scenario's components, then the caller's, in the order they run.
std::vector<SessionComponent*> inOrder(const ScenarioComponents& own,
                                       std::span<SessionComponent* const> more) {
  std::vector<SessionComponent*> all;
  for (const auto& c : own.components) all.push_back(c.get());
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

/// One session as it runs (runner.hpp's stages): its parts, the scenario's components and the caller's, what
/// is recorded so far and the state across ticks.
class SessionRun {
 public:
  explicit SessionRun(const SessionParts& parts);
  recordings::Session run();

 private:
  End controlTick(std::int64_t tick, double t_s);
  void applyRequests(const TickContext& ctx);
  void samplePilot(const TickContext& ctx, TickData& d);
  void recordFrame(const TickContext& ctx, const TickData& d, recordings::Frame& f);
  End stopRequested();
  void physicsStep(std::int64_t tick, double t_s);
  recordings::Session finish(End end);

  const SessionParts& parts_;
  const recordings::Scenario& sc_;
  ScenarioComponents own_;
  std::vector<SessionComponent*> components_;
  recordings::Session session_;
  std::optional<recordings::RunningSummary> running_;  // without the frames held: the summary as they come
  SessionEvents events_;
  SessionState st_;
  double dt_;
  std::int64_t ticks_per_control_, n_ticks_;
};

SessionRun::SessionRun(const SessionParts& parts)
    : parts_(parts),
      sc_(parts.scenario),
      own_(scenarioComponents(parts.scenario, parts.world, parts.plant)),
      components_(inOrder(own_, parts.components)),
      session_(sessionHeader(parts.scenario, parts.pilot, parts.sensor)),
      events_(session_, components_),
      dt_(1.0 / sc_.physics_hz),
      ticks_per_control_(sc_.physics_hz / sc_.control_hz),
      n_ticks_(static_cast<std::int64_t>(std::llround(sc_.duration_s * sc_.physics_hz))) {
  // Reserve at most an hour at 200 Hz up front: a day-long request must not claim gigabytes before it flies.
  constexpr std::int64_t kMaxReserve = 720000;
  if (parts.keep_frames) {
    session_.frames.reserve(
        static_cast<std::size_t>(std::min<std::int64_t>(n_ticks_ / ticks_per_control_ + 1, kMaxReserve)));
  } else {
    running_.emplace(sc_);
  }
  st_.in_soi.hold = std::max<std::int64_t>(1, std::llround(kSoiExitHold_s * sc_.control_hz));
  st_.hold_W = sc_.initial_position_W;
  st_.assist = sc_.assist;
}

recordings::Session SessionRun::run() {
  End end = End::kRunning;
  for (std::int64_t tick = 0; tick <= n_ticks_; ++tick) {
    const double t = static_cast<double>(tick) * dt_;
    if (tick % ticks_per_control_ == 0) end = controlTick(tick, t);
    if (end != End::kRunning || tick == n_ticks_) break;
    physicsStep(tick, t);
  }
  // An impact after the last control tick still crashed the session.
  if (end == End::kRunning) end = st_.impact_seen ? End::kCrashed : End::kCompleted;
  return finish(end);
}

End SessionRun::controlTick(std::int64_t tick, double t) {
  const vehicle::VehicleState& s = parts_.plant.state();
  const TickContext ctx{tick, t, sc_, parts_.world, s};
  events_.at(tick, t);
  for (auto* c : components_) c->beforeControl(ctx);  // 0
  applyRequests(ctx);

  recordings::Frame f;
  f.tick = tick;
  f.t_s = t;
  f.p_WB = s.p_WB;
  f.v_WB_W = s.v_WB_W;
  if (parts_.pilot) f.rpy_rad = vehicle::eulerRpy(s.q_WB);  // a tripod records zeros (eulerRpy(identity): -0)

  TickData d;
  d.reading = parts_.sensor.read(tick, t, s);  // 1 sense
  own_.assist->sense(ctx, d);                  // 2 field, 3 converter
  f.sensor_valid = d.reading.valid;
  fillCloudFields(f, d.cloud, d.correction);
  for (auto* c : components_) c->afterConverter(ctx, d, f, events_);     // 4 cues
  samplePilot(ctx, d);                                                   // 5 pilot
  own_.assist->correct(ctx, st_.assist, parts_.pilot != nullptr, d, f);  // 6 sum
  d.total = parts_.pilot ? vehicle::sumCommands(d.pilot.command, d.assist, sc_.vehicle.limits) : d.assist;
  st_.total = d.total;
  recordFrame(ctx, d, f);  // 7 record
  if (st_.impact_seen)
    return End::kCrashed;  // before a stop request: a crash and a quit at one tick is a crash
  return stopRequested();
}

void SessionRun::applyRequests(const TickContext& ctx) {
  TickRequests rq;
  for (auto* c : components_) c->requestControls(ctx, rq);
  if (rq.reset && parts_.pilot) {
    parts_.plant.reset(initialState(sc_));
    st_.touching.clear();
    st_.hold_W = sc_.initial_position_W;
    const vehicle::VehicleState& s = ctx.state;
    char text[96];
    std::snprintf(text, sizeof text, "back to the start at (%.2f, %.2f, %.2f) m", s.p_WB.x() + 0.0,
                  s.p_WB.y() + 0.0, s.p_WB.z() + 0.0);
    events_.emit(ev::kVehicleReset, text);
  }
  if (parts_.pilot) switchFlightMode(*parts_.pilot, rq, events_);
  if (rq.assist && *rq.assist != st_.assist) {
    st_.assist = *rq.assist;
    events_.emit(st_.assist ? ev::kAssistOn : ev::kAssistOff,
                 st_.assist ? "the pilot turned the assist on" : "the pilot turned the assist off");
  }
}

void SessionRun::samplePilot(const TickContext& ctx, TickData& d) {
  if (parts_.pilot) {
    d.pilot = parts_.pilot->sample(ctx.tick, ctx.t_s, ctx.state);
    if (d.pilot.connected != st_.pilot_connected) {
      st_.pilot_connected = d.pilot.connected;
      st_.hold_W = ctx.state.p_WB;
      events_.emit(st_.pilot_connected ? ev::kPilotConnect : ev::kPilotDisconnect,
                   st_.pilot_connected ? "pilot input resumed" : "pilot input lost: holding a level hover");
    }
    // No input is not a frozen last command: the vehicle levels off and holds where it is.
    if (!d.pilot.connected) d.pilot.command = input::holdHover(sc_.vehicle, ctx.state, st_.hold_W);
  }
  if (auto change = sensorChange(st_.sensor_usable, d.reading)) events_.emit(change->type, change->detail);
}

void SessionRun::recordFrame(const TickContext& ctx, const TickData& d, recordings::Frame& f) {
  f.pilot = d.pilot.command;
  f.pilot_raw = d.pilot.raw;
  f.pilot_connected = d.pilot.connected;
  f.avoidance = d.assist;
  f.total = d.total;
  if (const auto dist = distanceToObstacles(parts_.world, ctx.t_s, ctx.state.p_WB)) {
    f.clearance_m = std::max(*dist - sc_.vehicle.arm_radius_m, 0.0);  // hull, for every plant
  }
  f.in_contact = !st_.touching.empty();
  if (st_.in_soi.update(d.cloud.n_in_set > 0)) {
    events_.emit(st_.in_soi.on ? ev::kSoiEnter : ev::kSoiExit,
                 std::to_string(d.cloud.n_in_set) + " points in the SOI");
  }
  if (st_.cloud_nonfinite.update(d.cloud.n_nonfinite > 0)) {
    events_.emit(st_.cloud_nonfinite.on ? ev::kCloudNonfinite : ev::kCloudFinite,
                 std::to_string(d.cloud.n_nonfinite) + " points skipped");
  }
  own_.assist->record(ctx, f, events_);
  for (auto* c : components_) c->afterControl(ctx, d, f, events_);
  for (auto* c : components_) c->onFrame(f);
  if (running_)
    running_->frame(f);
  else
    session_.frames.push_back(std::move(f));
}

End SessionRun::stopRequested() {
  StopRequest stop = StopRequest::kNone;
  for (auto* c : components_) {
    const StopRequest r = c->stopRequest();
    if (r == StopRequest::kAbort || (r == StopRequest::kComplete && stop == StopRequest::kNone)) stop = r;
  }
  if (stop == StopRequest::kAbort) return End::kAborted;
  if (stop == StopRequest::kNone) return End::kRunning;
  events_.emit(ev::kPilotEnd, "the pilot ended the session");
  return End::kByPilot;
}

void SessionRun::physicsStep(std::int64_t tick, double t) {
  parts_.plant.step(st_.total, t);  // 8 physics
  events_.at(tick + 1, t + dt_);
  const auto& now = parts_.plant.contactIds();
  for (const PlantContact& c : parts_.plant.contacts()) {
    if (std::find(st_.touching.begin(), st_.touching.end(), c.obstacle_id) != st_.touching.end())
      continue;  // same episode
    events_.push(impactEvent(tick + 1, t + dt_, c));
    st_.impact_seen = st_.impact_seen || parts_.end_on_collision;
  }
  st_.touching = now;
}

recordings::Session SessionRun::finish(End end) {
  const bool aborted = end == End::kAborted;
  for (auto* c : components_) c->onSessionEnd(aborted);
  const char* status = aborted ? "aborted" : (end == End::kCrashed ? "crashed" : "completed");
  if (running_) {
    for (const auto& e : session_.events) running_->event(e);
    session_.summary = running_->summary(status);
  } else {
    session_.summary = recordings::summarize(sc_, session_.frames, session_.events, status);
  }
  return std::move(session_);
}

}  // namespace

void fillCloudFields(recordings::Frame& f, const avoidance::CloudField& cloud,
                     const avoidance::Correction& correction) {
  f.F_rep_B = cloud.force_total_B;
  f.F_capped_B = correction.force_capped_B;
  f.n_points = cloud.n_points;
  f.n_in_soi = cloud.n_in_set;
  f.n_nonfinite = cloud.n_nonfinite;
  f.n_beyond_braking = cloud.n_beyond_braking;
  if (std::isfinite(cloud.closest_m)) f.closest_point_m = cloud.closest_m;
}

std::optional<SensorChange> sensorChange(bool& usable, const SensorReading& reading) {
  if (reading.valid == usable) return std::nullopt;
  usable = reading.valid;
  if (usable) return SensorChange{ev::kSensorFresh, "cloud age " + std::to_string(reading.age_s) + " s"};
  if (reading.fault)
    return SensorChange{ev::kFault, "sensor capture failed: no data until a capture succeeds"};
  return SensorChange{ev::kSensorStale, "cloud age " + std::to_string(reading.age_s) + " s"};
}

recordings::Session sessionHeader(const recordings::Scenario& sc, const input::Pilot* pilot,
                                  const Sensor& sensor) {
  recordings::Session session;
  session.scenario = sc;
  session.sensor = sensor.name();
  session.haptics = sc.haptics.law == haptics::Law::kOff ? "none" : haptics::lawName(sc.haptics.law);
  if (!pilot) {
    session.pilot = kNoPilot;
    return session;
  }
  const input::PilotInfo info = pilot->info();
  session.pilot = info.type;
  session.input_device_name = info.device_name;
  session.input_device_guid = info.device_guid;
  session.input_mapping = info.mapping;
  if (const auto mode = pilot->flightMode()) session.flight_mode = input::flightModeName(*mode);
  return session;
}

recordings::Event impactEvent(std::int64_t tick, double t_s, const PlantContact& c) {
  const bool ground = c.obstacle_id == vehicle::Contact::kGroundId;
  recordings::Impact impact;
  if (!ground) impact.obstacle_id = c.obstacle_id;
  impact.speed_mps = c.closing_speed_mps;
  impact.p_W = c.p_W;
  impact.n_W = c.n_W;
  char text[160];
  std::snprintf(text, sizeof text, "%s at %.3f m/s closing speed, contact at (%.2f, %.2f, %.2f) m",
                ground ? "ground" : ("obstacle " + std::to_string(c.obstacle_id)).c_str(),
                c.closing_speed_mps, c.p_W.x() + 0.0, c.p_W.y() + 0.0, c.p_W.z() + 0.0);  // + 0.0: no "-0.00"
  return {tick, t_s, ground ? ev::kGroundContact : ev::kCollision, text, impact};
}

recordings::Session runSession(const SessionParts& parts) {
  return SessionRun(parts).run();
}

recordings::Session runSession(const recordings::Scenario& sc, const World& world, input::Pilot& pilot,
                               Sensor& sensor, std::span<SessionComponent* const> components,
                               bool end_on_collision) {
  OdePlant plant(sc, world);
  SessionParts parts{sc, world, sensor, plant, &pilot, components};
  parts.end_on_collision = end_on_collision;
  return runSession(parts);
}

recordings::Session runSession(const recordings::Scenario& sc) {
  const World world = buildWorld(sc);
  input::CruisePilot pilot(sc.pilot, sc.vehicle);
  const auto sensor = makeSensor(sc, world);
  return runSession(sc, world, pilot, *sensor);
}

}  // namespace pav::trainer

#include "trainer/session/runner.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "trainer/session/airspace_monitor.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/experiment.hpp"

namespace pav::trainer {
namespace {

namespace ev = recordings::events;

/// An edge detector for a condition that raises one event when it begins and another when it ends.
struct Latch {
  bool on = false;
  /// True when the condition changed since the last update.
  bool update(bool now) {
    if (now == on) return false;
    on = now;
    return true;
  }
};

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
  Latch cloud_nonfinite, filter_breach, filter_infeasible;
  bool sensor_usable = true;
  bool pilot_connected = true;
  bool assist = true;         // the scenario's, then as toggled (TickRequests)
  Eigen::Vector3d hold_W;     // where to hover while the pilot's input is lost: where it was lost
  std::vector<int> touching;  // obstacle ids in contact after the last step (kGroundId for the ground)
  vehicle::Command total;     // held over the physics steps until the next control tick
  Eigen::Vector3d filter_force_B = Eigen::Vector3d::Zero();  // the filter's last correction (eq 14 units)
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

vehicle::Command assistCommand(const avoidance::Correction& c) {
  vehicle::Command a;
  a.roll_rad = c.roll;
  a.pitch_rad = c.pitch;
  a.yaw_rate_radps = 0.0;  // the field never turns the vehicle
  a.thrust_n = c.thrust;
  return a;
}

// What the frame and the cues read of a filter tick, in the field's terms: the points used, those that bind
// (the "set" of the filter), the nearest, and the last tick's correction as the force.
avoidance::CloudField filterCloud(const avoidance::FilterTick& ft, const Eigen::Vector3d& last_force_B) {
  avoidance::CloudField c;
  c.n_points = ft.n_points;
  c.n_nonfinite = ft.n_nonfinite;
  c.n_in_set = ft.n_sensed;
  c.closest_m = ft.nearest_m;
  c.force_total_B = last_force_B;
  return c;
}

}  // namespace

avoidance::CloudField fieldFromReading(const avoidance::FieldParams& field, const SensorReading& reading,
                                       const Eigen::Vector3d& v_WB_B) {
  if (!reading.valid) {
    avoidance::CloudField none;
    none.closest_m = std::numeric_limits<double>::infinity();
    return none;
  }
  return reading.velocities_B.empty()
             ? avoidance::cloudField(field, reading.points_B, v_WB_B)
             : avoidance::cloudField(field, reading.points_B, v_WB_B, reading.velocities_B);
}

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
    session.pilot = kExperimentPilot;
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
  const recordings::Scenario& sc = parts.scenario;
  // The airspace checks belong to the scenario, so every session of it (fly, replay, tests) records them.
  std::optional<AirspaceMonitor> airspace;
  std::vector<SessionComponent*> with_airspace;
  if (hasAirspace(sc)) {
    with_airspace.push_back(&airspace.emplace(sc, parts.world));
    with_airspace.insert(with_airspace.end(), parts.components.begin(), parts.components.end());
  }
  const std::span<SessionComponent* const> components =
      airspace ? std::span<SessionComponent* const>(with_airspace) : parts.components;
  recordings::Session session = sessionHeader(sc, parts.pilot, parts.sensor);
  Plant& plant = parts.plant;

  const double dt = 1.0 / sc.physics_hz;
  const std::int64_t ticks_per_control = sc.physics_hz / sc.control_hz;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(sc.duration_s * sc.physics_hz));
  // Reserve at most an hour at 200 Hz up front: a day-long request must not claim gigabytes before it flies.
  constexpr std::int64_t kMaxReserve = 720000;
  std::optional<recordings::RunningSummary> running;  // without the frames held: the summary as they come
  if (parts.keep_frames) {
    session.frames.reserve(
        static_cast<std::size_t>(std::min<std::int64_t>(n_ticks / ticks_per_control + 1, kMaxReserve)));
  } else {
    running.emplace(sc);
  }

  SessionEvents events(session, components);
  SessionState st;
  st.in_soi.hold = std::max<std::int64_t>(1, std::llround(kSoiExitHold_s * sc.control_hz));
  st.hold_W = sc.initial_position_W;
  st.assist = sc.assist;
  bool aborted = false, ended_by_pilot = false;
  // assist.mode = improved: the improved assist's state (its memory) lives for the session.
  std::optional<avoidance::ImprovedAssist> improved;
  if (sc.assist_mode == avoidance::AssistMode::kImproved) {
    improved.emplace(sc.field, sc.converter, sc.improved, sc.vehicle.arm_radius_m,
                     sc.vehicle.mass_kg * sc.vehicle.gravity_mps2);
  }
  // assist.mode = filter: the safety filter; a camera sensor sees only its frustum.
  std::optional<avoidance::SafetyFilter> filter;
  if (sc.assist_mode == avoidance::AssistMode::kFilter) {
    const avoidance::FilterVehicle fv{sc.vehicle.arm_radius_m, sc.vehicle.mass_kg, sc.vehicle.gravity_mps2,
                                      sc.vehicle.limits.max_tilt_rad, sc.vehicle.limits.max_thrust_n};
    avoidance::FilterParams fp = sc.filter;
    // At least the lattice's coverage radius, and the sampled obstacles' measured one (docs/field.md, A1).
    fp.margin_m = std::max(recordings::filterMargin_m(sc), sampledCoverage_m(parts.world));
    filter.emplace(fp, fv, sc.field, sc.converter, sc.sensor.type != recordings::SensorSpec::Type::kPoints,
                   1.0 / sc.control_hz);
  }
  bool impact_seen = false, crashed = false;  // --end-on-collision

  for (std::int64_t tick = 0; tick <= n_ticks; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    if (tick % ticks_per_control == 0) {
      const vehicle::VehicleState& s = plant.state();
      const TickContext ctx{tick, t, sc, parts.world, s};
      events.at(tick, t);
      for (auto* c : components) c->beforeControl(ctx);
      TickRequests rq;
      for (auto* c : components) c->requestControls(ctx, rq);
      if (rq.reset && parts.pilot) {
        plant.reset(initialState(sc));
        st.touching.clear();
        st.hold_W = sc.initial_position_W;
        char text[96];
        std::snprintf(text, sizeof text, "back to the start at (%.2f, %.2f, %.2f) m", s.p_WB.x() + 0.0,
                      s.p_WB.y() + 0.0, s.p_WB.z() + 0.0);
        events.emit(ev::kVehicleReset, text);
      }
      if (parts.pilot) switchFlightMode(*parts.pilot, rq, events);
      if (rq.assist && *rq.assist != st.assist) {
        st.assist = *rq.assist;
        events.emit(st.assist ? ev::kAssistOn : ev::kAssistOff,
                    st.assist ? "the pilot turned the assist on" : "the pilot turned the assist off");
      }

      recordings::Frame f;
      f.tick = tick;
      f.t_s = t;
      f.p_WB = s.p_WB;
      f.v_WB_W = s.v_WB_W;
      if (parts.pilot)
        f.rpy_rad = vehicle::eulerRpy(s.q_WB);  // a tripod records zeros (eulerRpy(identity) gives -0 pitch)

      TickData d;
      const Eigen::Vector3d v_WB_B = s.q_WB.conjugate() * s.v_WB_W;
      d.reading = parts.sensor.read(tick, t, s);  // 1 sense
      if (filter) {  // 2 the filter's constraints (its correction needs the pilot's command: step 6)
        filter->update(d.reading.points_B, d.reading.velocities_B, d.reading.valid, s.p_WB, s.q_WB, s.v_WB_W);
        d.cloud = filterCloud(filter->last(), st.filter_force_B);
      } else {
        d.cloud = improved ? improved->update(d.reading.points_B, d.reading.velocities_B, d.reading.valid,
                                              s.p_WB, s.q_WB, s.v_WB_W, t)
                           : fieldFromReading(sc.field, d.reading, v_WB_B);      // 2 field
        d.correction = avoidance::convert(sc.converter, d.cloud.force_total_B);  // 3 converter
      }
      f.sensor_valid = d.reading.valid;
      fillCloudFields(f, d.cloud, d.correction);
      for (auto* c : components) c->afterConverter(ctx, d, f, events);  // 4 cues

      if (parts.pilot) {  // 5 pilot
        d.pilot = parts.pilot->sample(tick, t, s);
        if (d.pilot.connected != st.pilot_connected) {
          st.pilot_connected = d.pilot.connected;
          st.hold_W = s.p_WB;
          events.emit(st.pilot_connected ? ev::kPilotConnect : ev::kPilotDisconnect,
                      st.pilot_connected ? "pilot input resumed" : "pilot input lost: holding a level hover");
        }
        // No input is not a frozen last command: the vehicle levels off and holds where it is.
        if (!d.pilot.connected) d.pilot.command = input::holdHover(sc.vehicle, s, st.hold_W);
      }
      if (auto change = sensorChange(st.sensor_usable, d.reading)) events.emit(change->type, change->detail);

      if (filter && parts.pilot) {  // 6 the filter on the pilot's command (zero where it is safe)
        const avoidance::Correction c =
            st.assist ? filter->filter(d.pilot.command.roll_rad, d.pilot.command.pitch_rad,
                                       d.pilot.command.thrust_n)
                      : avoidance::Correction{};
        st.filter_force_B = c.force_capped_B;
        d.correction = c;
        f.F_rep_B = c.force_capped_B;  // the filter's correction as eq 14's force: what the cues render
        f.F_capped_B = c.force_capped_B;
        if (st.assist) d.assist = assistCommand(c);
      } else if (st.assist) {  // 6 sum
        d.assist = assistCommand(
            improved && parts.pilot ? improved->authority(d.correction, d.pilot.command.roll_rad,
                                                          d.pilot.command.pitch_rad, d.pilot.command.thrust_n)
                                    : d.correction);
      }
      d.total = parts.pilot ? vehicle::sumCommands(d.pilot.command, d.assist, sc.vehicle.limits) : d.assist;
      st.total = d.total;

      f.pilot = d.pilot.command;  // 7 record
      f.pilot_raw = d.pilot.raw;
      f.pilot_connected = d.pilot.connected;
      f.avoidance = d.assist;
      f.total = d.total;
      if (const auto dist = distanceToObstacles(parts.world, t, s.p_WB)) {
        f.clearance_m = std::max(*dist - sc.vehicle.arm_radius_m, 0.0);  // hull, for every plant
      }
      f.in_contact = !st.touching.empty();
      if (st.in_soi.update(d.cloud.n_in_set > 0)) {
        events.emit(st.in_soi.on ? ev::kSoiEnter : ev::kSoiExit,
                    std::to_string(d.cloud.n_in_set) + " points in the SOI");
      }
      if (st.cloud_nonfinite.update(d.cloud.n_nonfinite > 0)) {
        events.emit(st.cloud_nonfinite.on ? ev::kCloudNonfinite : ev::kCloudFinite,
                    std::to_string(d.cloud.n_nonfinite) + " points skipped");
      }
      if (improved) {  // what the improved assist adds to the frame (docs/field.md)
        f.extra.push_back({"assist.n_memory", static_cast<double>(improved->last().n_memory)});
        f.extra.push_back({"assist.authority", improved->last().authority});
        if (sc.improved.ground.on) f.extra.push_back({"assist.ground", improved->last().ground});
      }
      if (filter) {  // what the filter adds to the frame, and its assumptions' breaches (docs/field.md)
        const avoidance::FilterTick& ft = filter->last();
        f.extra.push_back({"filter.active", static_cast<double>(ft.n_active)});
        f.extra.push_back({"filter.changed", ft.changed ? 1.0 : 0.0});
        f.extra.push_back({"filter.barrier",
                           std::isfinite(ft.barrier_m) ? std::optional<double>(ft.barrier_m) : std::nullopt});
        if (st.filter_breach.update(ft.barrier_m < -1e-3)) {
          char text[200];
          if (st.filter_breach.on) {
            std::snprintf(
                text, sizeof text,
                "a %s point %.2f m from the centre, closing at %.2f m/s, is %.2f m inside the braking "
                "barrier: outside the guarantee's assumptions",
                ft.barrier_moving ? "moving" : "static", ft.barrier_range_m, ft.barrier_closing_mps,
                -ft.barrier_m);
          } else {
            std::snprintf(text, sizeof text, "every barrier met again");
          }
          events.emit(st.filter_breach.on ? ev::kFilterBreach : ev::kFilterClear, text);
        }
        if (st.filter_infeasible.update(!ft.feasible)) {
          events.emit(st.filter_infeasible.on ? ev::kFilterInfeasible : ev::kFilterFeasible,
                      st.filter_infeasible.on ? "no command meets every bound: braking against the motion"
                                              : "the bounds can be met again");
        }
      }
      if (const auto w = plant.windNow()) {  // a scenario with wind: what acts on the body over the next step
        f.extra.push_back({"wind.x", w->x()});
        f.extra.push_back({"wind.y", w->y()});
        f.extra.push_back({"wind.z", w->z()});
      }
      for (auto* c : components) c->afterControl(ctx, d, f, events);
      for (auto* c : components) c->onFrame(f);
      if (running)
        running->frame(f);
      else
        session.frames.push_back(std::move(f));
      if (impact_seen) {  // before a stop request: a crash and a quit at the same tick is a crash
        crashed = true;
        break;
      }
      StopRequest stop = StopRequest::kNone;
      for (auto* c : components) {
        const StopRequest r = c->stopRequest();
        if (r == StopRequest::kAbort || (r == StopRequest::kComplete && stop == StopRequest::kNone)) stop = r;
      }
      if (stop == StopRequest::kAbort) {
        aborted = true;
        break;
      }
      if (stop == StopRequest::kComplete) {
        ended_by_pilot = true;
        events.emit(ev::kPilotEnd, "the pilot ended the session");
        break;
      }
    }
    if (tick == n_ticks) break;
    plant.step(st.total, t);  // 8 physics
    events.at(tick + 1, t + dt);
    const auto& now = plant.contactIds();
    for (const PlantContact& c : plant.contacts()) {
      if (std::find(st.touching.begin(), st.touching.end(), c.obstacle_id) != st.touching.end())
        continue;  // same episode
      events.push(impactEvent(tick + 1, t + dt, c));
      impact_seen = impact_seen || parts.end_on_collision;
    }
    st.touching = now;
  }
  if (impact_seen && !aborted && !ended_by_pilot)
    crashed = true;  // the impact came after the last control tick
  for (auto* c : components) c->onSessionEnd(aborted);
  const char* status = aborted ? "aborted" : (crashed ? "crashed" : "completed");
  if (running) {
    for (const auto& e : session.events) running->event(e);
    session.summary = running->summary(status);
  } else {
    session.summary = recordings::summarize(sc, session.frames, session.events, status);
  }
  return session;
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

recordings::Session runExperiment(const recordings::Scenario& sc, const World& world, Sensor& sensor,
                                  std::span<SessionComponent* const> components, bool keep_frames) {
  TripodPlant plant(sc);
  OpticalAxes optical(sc.sensor.rig.R_BC());
  std::vector<SessionComponent*> all{&optical};
  all.insert(all.end(), components.begin(), components.end());
  SessionParts parts{sc, world, sensor, plant, nullptr, all};
  parts.keep_frames = keep_frames;
  return runSession(parts);
}

}  // namespace pav::trainer

#include "trainer/session_loop.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/cruise_pilot.hpp"
#include "recordings/metrics.hpp"
#include "trainer/camera_sensor.hpp"
#include "trainer/sensor.hpp"
#include "trainer/world.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {
namespace {

}  // namespace

recordings::Session runSession(const recordings::Scenario& sc, const LoopOptions& options) {
  const World world = buildWorld(sc);
  input::CruisePilot pilot(sc.pilot, sc.vehicle);
  const auto sensor = makeSensor(sc, world);
  return runSession(sc, world, pilot, *sensor, options);
}

avoidance::CloudField fieldOf(const avoidance::FieldParams& field, const SensorReading& reading,
                              const Eigen::Vector3d& v_WB_B) {
  if (!reading.valid) {
    avoidance::CloudField none;
    none.closest_m = std::numeric_limits<double>::infinity();
    return none;
  }
  return reading.velocities_B.empty() ? avoidance::cloudField(field, reading.points_B, v_WB_B)
                                      : avoidance::cloudField(field, reading.points_B, v_WB_B, reading.velocities_B);
}

void recordCloud(recordings::Frame& f, const avoidance::CloudField& cloud, const avoidance::Correction& correction) {
  f.F_rep_B = cloud.force_total_B;
  f.F_capped_B = correction.force_capped_B;
  f.n_points = cloud.n_points;
  f.n_in_soi = cloud.n_in_set;
  f.n_nonfinite = cloud.n_nonfinite;
  if (std::isfinite(cloud.closest_m)) f.closest_point_m = cloud.closest_m;
}

std::optional<SensorChange> sensorChange(bool& usable, const SensorReading& reading) {
  if (reading.valid == usable) return std::nullopt;
  usable = reading.valid;
  if (usable) return SensorChange{"sensor_fresh", "cloud age " + std::to_string(reading.age_s) + " s"};
  if (reading.fault) return SensorChange{"fault", "sensor capture failed: no data until a capture succeeds"};
  return SensorChange{"sensor_stale", "cloud age " + std::to_string(reading.age_s) + " s"};
}

recordings::Session sessionHeader(const recordings::Scenario& sc, const input::Pilot& pilot, const Sensor& sensor) {
  recordings::Session session;
  session.scenario = sc;
  session.sensor = sensor.name();
  const input::PilotInfo info = pilot.info();
  session.pilot = info.type;
  session.input_device_name = info.device_name;
  session.input_device_guid = info.device_guid;
  session.input_mapping = info.mapping;
  return session;
}

recordings::Session runSession(const recordings::Scenario& sc, const World& world, input::Pilot& pilot,
                               Sensor& sensor, const LoopOptions& options) {
  recordings::Session session = sessionHeader(sc, pilot, sensor);

  vehicle::VehicleState initial;
  initial.p_WB = sc.initial_position_W;
  initial.v_WB_W = sc.initial_velocity_W;
  initial.rotor_thrust_n.fill(sc.vehicle.mass_kg * sc.vehicle.gravity_mps2 / 4.0);  // start in hover
  const double dt = 1.0 / sc.physics_hz;
  vehicle::Simulation sim(sc.vehicle, world.boxes, initial, dt, movingBoxesAt(world, 0.0));

  const std::int64_t ticks_per_control = sc.physics_hz / sc.control_hz;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(sc.duration_s * sc.physics_hz));
  session.frames.reserve(static_cast<std::size_t>(n_ticks / ticks_per_control + 1));

  const auto event = [&](std::int64_t at_tick, double at_t, std::string type, std::string detail) {
    session.events.push_back({at_tick, at_t, std::move(type), std::move(detail)});
    if (options.on_event) options.on_event(session.events.back());
  };
  bool in_soi = false, cloud_bad = false, sensor_ok = true, pilot_ok = true;
  Eigen::Vector3d hold_W = sc.initial_position_W;  // where to hover while the pilot's input is lost
  std::vector<int> touching;  // obstacle ids in contact last step (kGroundId for the ground)
  vehicle::Command total;
  bool aborted = false;

  for (std::int64_t tick = 0; tick <= n_ticks; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    if (tick % ticks_per_control == 0) {
      const vehicle::VehicleState& s = sim.state();
      const Eigen::Vector3d v_WB_B = s.q_WB.conjugate() * s.v_WB_W;
      const SensorReading reading = sensor.read(tick, t, s);
      const avoidance::CloudField cloud = fieldOf(sc.field, reading, v_WB_B);
      const auto correction = avoidance::convert(sc.converter, cloud.force_total_B);
      if (options.before_control) options.before_control();
      input::PilotSample pilot_sample = pilot.sample(tick, t, s);
      if (pilot_sample.connected != pilot_ok) {
        pilot_ok = pilot_sample.connected;
        hold_W = s.p_WB;
        event(tick, t, pilot_ok ? "pilot_connect" : "pilot_disconnect",
              pilot_ok ? "pilot input resumed" : "pilot input lost: holding a level hover");
      }
      // No input is not a frozen last command: the vehicle levels off and holds where it is.
      if (!pilot_sample.connected) pilot_sample.command = input::holdHover(sc.vehicle, s, hold_W);
      if (auto change = sensorChange(sensor_ok, reading)) event(tick, t, change->type, change->detail);

      recordings::Frame f;
      f.tick = tick;
      f.t_s = t;
      f.p_WB = s.p_WB;
      f.v_WB_W = s.v_WB_W;
      f.rpy_rad = vehicle::eulerRpy(s.q_WB);
      f.pilot = pilot_sample.command;
      f.pilot_raw = pilot_sample.raw;
      f.pilot_connected = pilot_sample.connected;
      f.sensor_valid = reading.valid;
      if (sc.assist) f.avoidance = {correction.roll, correction.pitch, 0.0, correction.thrust};
      total = vehicle::sumCommands(f.pilot, f.avoidance, sc.vehicle.limits);
      f.total = total;
      recordCloud(f, cloud, correction);
      if (const auto d = distanceToObstacles(world, t, s.p_WB)) f.clearance_m = std::max(*d - sc.vehicle.arm_radius_m, 0.0);
      f.in_contact = !touching.empty();

      if ((cloud.n_in_set > 0) != in_soi) {
        in_soi = !in_soi;
        event(tick, t, in_soi ? "soi_enter" : "soi_exit", std::to_string(cloud.n_in_set) + " points in the SOI");
      }
      if ((cloud.n_nonfinite > 0) != cloud_bad) {
        cloud_bad = !cloud_bad;
        event(tick, t, cloud_bad ? "cloud_nonfinite" : "cloud_finite",
                   std::to_string(cloud.n_nonfinite) + " points skipped");
      }
      if (options.on_frame) options.on_frame(f);
      session.frames.push_back(f);
      if (options.should_stop && options.should_stop()) {
        aborted = true;
        break;
      }
      if (options.pace) options.pace(t);
    }
    if (tick == n_ticks) break;
    // Moving obstacles where their script puts them now, moving on over the step.
    for (std::size_t i = 0; i < world.moving_boxes.size(); ++i) {
      const auto& m = world.moving_boxes[i];
      const auto& spec = *world.objects[m.object].spec;
      sim.moveObstacle(i, centerAt(spec, t) + m.box.center_W, velocityAt(spec, t));
    }
    sim.step(total);

    std::vector<int> now;
    for (const auto& c : sim.contacts()) {
      if (std::find(now.begin(), now.end(), c.obstacle_id) == now.end()) now.push_back(c.obstacle_id);
    }
    for (int id : now) {
      if (std::find(touching.begin(), touching.end(), id) != touching.end()) continue;  // same episode
      const bool ground = id == vehicle::Contact::kGroundId;
      const Eigen::Vector3d& v = sim.state().v_WB_W;
      event(tick + 1, t + dt, ground ? "ground_contact" : "collision",
                 (ground ? std::string("ground") : "obstacle " + std::to_string(id)) + " at " +
                     std::to_string(v.norm()) + " m/s");
    }
    touching = std::move(now);
  }
  session.summary = recordings::summarize(sc, session.frames, session.events, aborted ? "aborted" : "completed");
  return session;
}

}  // namespace pav::trainer

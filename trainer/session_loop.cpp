#include "trainer/session_loop.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/cruise_pilot.hpp"
#include "trainer/camera_sensor.hpp"
#include "trainer/sensor.hpp"
#include "trainer/world.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {
namespace {

// Forward speed at or under which the vehicle counts as stopped short of the obstacle.
constexpr double kStoppedSpeed_mps = 0.1;

// Tracks what the summary needs while frames go by (frames may not be kept).
class SummaryBuilder {
 public:
  SummaryBuilder(const std::vector<vehicle::Box>& boxes, double hull_m) : boxes_(boxes), hull_m_(hull_m) {}

  void observe(const recordings::Frame& f) {
    if (f.clearance_m) s_.min_clearance_m = std::min(s_.min_clearance_m.value_or(*f.clearance_m), *f.clearance_m);
    if (f.closest_point_m) {
      s_.min_closest_point_m = std::min(s_.min_closest_point_m.value_or(*f.closest_point_m), *f.closest_point_m);
    }
    s_.max_altitude_m = std::max(s_.max_altitude_m, f.p_WB.z());
    if (f.n_in_soi > 0 && (!s_.stop || f.v_WB_W.x() < s_.stop->speed_mps)) {
      s_.stop = recordings::StopPoint{f.t_s,          f.v_WB_W.x(), f.v_WB_W.x() <= kStoppedSpeed_mps,
                                      f.p_WB,         f.clearance_m.value_or(0.0), f.closest_point_m.value_or(0.0)};
    }
    for (const auto& b : boxes_) {
      const Eigen::Vector3d d = (f.p_WB - b.center_W).cwiseAbs() - 0.5 * b.size_m;
      if (d.x() < 0.0 && d.y() < 0.0) {  // over (or in) the footprint
        over_footprint_ = true;
        below_top_ = below_top_ || f.p_WB.z() - hull_m_ < b.center_W.z() + 0.5 * b.size_m.z();
      }
    }
    s_.final_position_W = f.p_WB;
    s_.duration_s = f.t_s;
  }

  recordings::Summary finish(int collisions, int ground_contacts) {
    s_.collisions = collisions;
    s_.ground_contacts = ground_contacts;
    s_.passed_obstacles = !boxes_.empty() && std::all_of(boxes_.begin(), boxes_.end(), [&](const vehicle::Box& b) {
      return s_.final_position_W.x() > b.center_W.x() + 0.5 * b.size_m.x() + hull_m_;
    });
    s_.climbed_over = s_.passed_obstacles && over_footprint_ && !below_top_ && collisions == 0;
    return s_;
  }

 private:
  const std::vector<vehicle::Box>& boxes_;
  double hull_m_;
  recordings::Summary s_;
  bool over_footprint_ = false, below_top_ = false;
};

}  // namespace

recordings::Session runSession(const recordings::Scenario& sc, const LoopOptions& options) {
  const World world = buildWorld(sc);
  input::CruisePilot pilot(sc.pilot, sc.vehicle);
  const auto sensor = makeSensor(sc, world);
  return runSession(sc, world, pilot, *sensor, options);
}

recordings::Session runSession(const recordings::Scenario& sc, const World& world, input::Pilot& pilot,
                               Sensor& sensor, const LoopOptions& options) {
  recordings::Session session;
  session.scenario = sc;
  session.sensor = sensor.name();
  const input::PilotInfo pilot_info = pilot.info();
  session.pilot = pilot_info.type;
  session.input_device_name = pilot_info.device_name;
  session.input_device_guid = pilot_info.device_guid;
  session.input_mapping = pilot_info.mapping;

  vehicle::VehicleState initial;
  initial.p_WB = sc.initial_position_W;
  initial.v_WB_W = sc.initial_velocity_W;
  initial.rotor_thrust_n.fill(sc.vehicle.mass_kg * sc.vehicle.gravity_mps2 / 4.0);  // start in hover
  const double dt = 1.0 / sc.physics_hz;
  vehicle::Simulation sim(sc.vehicle, world.boxes, initial, dt);

  const std::int64_t ticks_per_control = sc.physics_hz / sc.control_hz;
  const auto n_ticks = static_cast<std::int64_t>(std::llround(sc.duration_s * sc.physics_hz));
  if (options.record_frames) session.frames.reserve(static_cast<std::size_t>(n_ticks / ticks_per_control + 1));

  const auto event = [&](std::int64_t at_tick, double at_t, std::string type, std::string detail) {
    session.events.push_back({at_tick, at_t, std::move(type), std::move(detail)});
    if (options.on_event) options.on_event(session.events.back());
  };
  SummaryBuilder summary(world.boxes, sc.vehicle.arm_radius_m);
  bool in_soi = false, cloud_bad = false, sensor_ok = true, pilot_ok = true;
  Eigen::Vector3d hold_W = sc.initial_position_W;  // where to hover while the pilot's input is lost
  std::vector<int> touching;  // obstacle ids in contact last step (kGroundId for the ground)
  int collisions = 0, ground_contacts = 0;
  vehicle::Command total;
  bool aborted = false;

  for (std::int64_t tick = 0; tick <= n_ticks; ++tick) {
    const double t = static_cast<double>(tick) * dt;
    if (tick % ticks_per_control == 0) {
      const vehicle::VehicleState& s = sim.state();
      const Eigen::Vector3d v_WB_B = s.q_WB.conjugate() * s.v_WB_W;
      const SensorReading reading = sensor.read(tick, t, s);
      avoidance::CloudField cloud;
      cloud.closest_m = std::numeric_limits<double>::infinity();
      if (reading.valid) {
        cloud = reading.velocities_B.empty() ? avoidance::cloudField(sc.field, reading.points_B, v_WB_B)
                                             : avoidance::cloudField(sc.field, reading.points_B, v_WB_B,
                                                                     reading.velocities_B);
      }
      const auto correction = avoidance::convert(sc.converter, cloud.force_total_B);
      input::PilotSample pilot_sample = pilot.sample(tick, t, s);
      if (pilot_sample.connected != pilot_ok) {
        pilot_ok = pilot_sample.connected;
        hold_W = s.p_WB;
        event(tick, t, pilot_ok ? "pilot_connect" : "pilot_disconnect",
              pilot_ok ? "pilot input resumed" : "pilot input lost: holding a level hover");
      }
      // No input is not a frozen last command: the vehicle levels off and holds where it is.
      if (!pilot_sample.connected) pilot_sample.command = input::holdHover(sc.vehicle, s, hold_W);
      if (reading.valid != sensor_ok) {
        sensor_ok = reading.valid;
        event(tick, t, sensor_ok ? "sensor_fresh" : "sensor_stale",
              "cloud age " + std::to_string(reading.age_s) + " s");
      }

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
      f.F_rep_B = cloud.force_total_B;
      f.F_capped_B = correction.force_capped_B;
      f.n_points = cloud.n_points;
      f.n_in_soi = cloud.n_in_set;
      f.n_nonfinite = cloud.n_nonfinite;
      if (std::isfinite(cloud.closest_m)) f.closest_point_m = cloud.closest_m;
      if (auto d = distanceToBoxes(world.boxes, s.p_WB)) f.clearance_m = std::max(*d - sc.vehicle.arm_radius_m, 0.0);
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
      summary.observe(f);
      if (options.on_frame) options.on_frame(f);
      if (options.record_frames) session.frames.push_back(f);
      if (options.should_stop && options.should_stop()) {
        aborted = true;
        break;
      }
      if (options.pace) options.pace(t);
    }
    if (tick == n_ticks) break;
    sim.step(total);

    std::vector<int> now;
    for (const auto& c : sim.contacts()) {
      if (std::find(now.begin(), now.end(), c.obstacle_id) == now.end()) now.push_back(c.obstacle_id);
    }
    for (int id : now) {
      if (std::find(touching.begin(), touching.end(), id) != touching.end()) continue;  // same episode
      const bool ground = id == vehicle::Contact::kGroundId;
      (ground ? ground_contacts : collisions)++;
      const Eigen::Vector3d& v = sim.state().v_WB_W;
      event(tick + 1, t + dt, ground ? "ground_contact" : "collision",
                 (ground ? std::string("ground") : "obstacle " + std::to_string(id)) + " at " +
                     std::to_string(v.norm()) + " m/s");
    }
    touching = std::move(now);
  }
  session.summary = summary.finish(collisions, ground_contacts);
  if (aborted) session.summary.status = "aborted";
  return session;
}

}  // namespace pav::trainer

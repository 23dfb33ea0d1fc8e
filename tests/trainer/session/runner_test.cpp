#include "trainer/session/runner.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/json/schema_validator.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "support/csv_rows.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/world/world.hpp"

namespace {

const pav::recordings::Scenario& headon() {
  static const auto s = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  return s;
}

}  // namespace

TEST_CASE("the paper's head-on case: slows at the SOI, stops short, climbs over, flies on", "[functional]") {
  const auto session = pav::trainer::runSession(headon());
  const auto& m = session.summary;
  REQUIRE(m.stop);
  CHECK(m.stop->stopped);
  CHECK(m.stop->clearance_m > 0.5);  // stopped short of the cube, not against it
  CHECK(m.climbed_over);
  CHECK(m.passed_obstacles);
  CHECK(m.collisions == 0);
  CHECK(m.ground_contacts == 0);
  // Before the SOI the correction is zero; the first slowing comes with the first point in the SOI.
  bool seen_soi = false;
  for (const auto& f : session.frames) {
    if (f.n_in_soi > 0) seen_soi = true;
    if (!seen_soi) {
      REQUIRE(f.avoidance.pitch_rad == 0.0);
      REQUIRE(f.F_rep_B.isZero(0.0));
    }
  }
  CHECK(seen_soi);
  REQUIRE(!session.events.empty());
  CHECK(session.events.front().type == "soi_enter");
}

TEST_CASE("without the assist the careless approach hits the cube", "[functional]") {
  auto sc = headon();
  sc.assist = false;
  sc.duration_s = 10.0;
  const auto session = pav::trainer::runSession(sc);
  CHECK(session.summary.collisions >= 1);
  CHECK_FALSE(session.summary.climbed_over);
}

TEST_CASE("impact: the no-assist head-on hits the cube at its closing speed before contact (~1.8 m/s)",
          "[functional]") {
  auto sc = headon();
  sc.assist = false;
  sc.duration_s = 8.0;
  const auto session = pav::trainer::runSession(sc);
  const auto hit = std::find_if(session.events.begin(), session.events.end(),
                                [](const auto& e) { return e.type == "collision"; });
  REQUIRE(hit != session.events.end());
  REQUIRE(hit->impact);
  const auto& impact = *hit->impact;
  CHECK(impact.obstacle_id == 1);
  // Oracle: the recorded velocity along the face normal at the last frame before contact (5 ms earlier; drag
  // takes ~0.1 % in that time), not the speed left after the contact step (~0.1 m/s).
  const auto before = std::find_if(session.frames.rbegin(), session.frames.rend(),
                                   [&](const auto& f) { return f.tick < hit->tick; });
  REQUIRE(before != session.frames.rend());
  const double v_normal = -before->v_WB_W.dot(impact.n_W);
  CHECK(impact.speed_mps == Approx(v_normal).epsilon(0.01));
  CHECK(impact.speed_mps == Approx(1.82).margin(0.05));
  CHECK(impact.n_W.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0), 1e-6));  // the cube's near face, x = 11
  CHECK(impact.p_W.x() == Approx(11.0).margin(0.01));
  CHECK(hit->detail.find("obstacle 1 at 1.8") == 0);

  // The outcome reads as a crash, and what a crash makes meaningless is null, not 0.
  const auto& m = session.summary;
  CHECK(m.outcome == "CRASH");
  REQUIRE(m.max_impact_speed_mps);
  CHECK(*m.max_impact_speed_mps == Approx(impact.speed_mps));
  CHECK(m.in_contact_at_end);
  REQUIRE(m.stop);
  CHECK(m.stop->in_contact);
  CHECK_FALSE(m.stop->stopped);
  CHECK_FALSE(m.metrics.standoff_m);    // it never kept a distance
  CHECK_FALSE(m.metrics.disagreement);  // no assist, nothing to disagree with
  REQUIRE(m.metrics.min_ttc_s);         // it did approach: the last TTC before contact
  CHECK(*m.metrics.min_ttc_s > 0.0);

  // The event's impact goes through the file and the schema.
  const auto j = nlohmann::json::parse(pav::recordings::sessionJson(session));
  const pav::test::SchemaValidator schema;
  INFO(schema.errors(j));
  CHECK(schema.errors(j).empty());
  const auto file = std::filesystem::temp_directory_path() / "pav_impact_test.json";
  pav::recordings::writeSession(session, file.string());
  const auto back = pav::recordings::readSession(file.string());
  std::filesystem::remove(file);
  REQUIRE(back.events.size() == session.events.size());
  const auto& read = back.events[static_cast<std::size_t>(hit - session.events.begin())];
  REQUIRE(read.impact);
  CHECK(read.impact->speed_mps == impact.speed_mps);
  CHECK(read.impact->p_W == impact.p_W);
  CHECK(back.summary.outcome == "CRASH");
}

TEST_CASE("outcome classes on flights with known outcomes: SAFE, CONTACT, CRASH", "[functional]") {
  SECTION("the assisted head-on stops short and climbs over: SAFE, with a stand-off") {
    const auto m = pav::trainer::runSession(headon()).summary;
    CHECK(m.outcome == "SAFE");
    CHECK_FALSE(m.max_impact_speed_mps);
    CHECK_FALSE(m.in_contact_at_end);
    REQUIRE(m.metrics.standoff_m);
    CHECK(*m.metrics.standoff_m > 0.5);
    REQUIRE(m.metrics.disagreement);  // the cruise pilot holds its forward command against the braking
  }
  SECTION("creeping into a cube at 0.3 m/s is a touch: CONTACT") {
    auto sc = headon();
    sc.assist = false;
    sc.duration_s = 8.0;
    sc.obstacles.front().center_W = Eigen::Vector3d(2.5, 0.0, 1.0);  // near face at x = 1.5
    sc.initial_velocity_W = Eigen::Vector3d(0.3, 0.0, 0.0);
    sc.pilot.speed_mps = 0.3;
    const auto session = pav::trainer::runSession(sc);
    const auto& m = session.summary;
    REQUIRE(m.collisions >= 1);
    REQUIRE(m.max_impact_speed_mps);
    CHECK(*m.max_impact_speed_mps < 0.5);
    CHECK(*m.max_impact_speed_mps > 0.1);
    CHECK(m.outcome == "CONTACT");
  }
  SECTION("the same at 1.8 m/s: CRASH") {
    auto sc = headon();
    sc.assist = false;
    sc.duration_s = 8.0;
    CHECK(pav::trainer::runSession(sc).summary.outcome == "CRASH");
  }
}

TEST_CASE(
    "end on collision: the session ends at the first impact, status crashed, a prefix of the full flight",
    "[functional]") {
  auto sc = headon();
  sc.assist = false;
  sc.duration_s = 10.0;
  const auto full = pav::trainer::runSession(sc);
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  pav::trainer::PointsSensor sensor(world);
  const auto crashed = pav::trainer::runSession(sc, world, pilot, sensor, {}, true);
  CHECK(crashed.summary.status == "crashed");
  CHECK(crashed.summary.collisions == 1);
  REQUIRE(!crashed.frames.empty());
  const auto hit = std::find_if(crashed.events.begin(), crashed.events.end(),
                                [](const auto& e) { return e.type == "collision"; });
  REQUIRE(hit != crashed.events.end());
  // The last frame is the first control tick after the impact, and shows the contact.
  const auto per_control = sc.physics_hz / sc.control_hz;
  CHECK(crashed.frames.back().tick >= hit->tick);
  CHECK(crashed.frames.back().tick < hit->tick + per_control);
  CHECK(crashed.frames.back().in_contact);
  REQUIRE(full.frames.size() > crashed.frames.size());
  for (std::size_t i = 0; i < crashed.frames.size(); ++i) {
    REQUIRE(pav::recordings::frameDifference(full.frames[i], crashed.frames[i]).empty());
  }
  const auto j = nlohmann::json::parse(pav::recordings::sessionJson(crashed));
  const pav::test::SchemaValidator schema;
  INFO(schema.errors(j));
  CHECK(schema.errors(j).empty());
}

TEST_CASE("a figure walking into the vehicle's path is collided with, and the clearance sees it",
          "[functional]") {
  // Assist off: the careless pilot cruises at 2 m/s along +x at 1 m; a person walks towards it along -x.
  auto sc = headon();
  sc.assist = false;
  sc.duration_s = 4.0;
  pav::recordings::ObstacleSpec person;
  person.id = 5;
  person.shape = pav::recordings::ObstacleSpec::Shape::kFigure;
  person.center_W = Eigen::Vector3d(9.0, 0.0, 0.875);
  person.size_m = Eigen::Vector3d(0.3, 0.5, 1.75);
  person.velocity_W = Eigen::Vector3d(-1.0, 0.0, 0.0);
  person.n_points = 0;
  sc.obstacles = {person};
  const auto session = pav::trainer::runSession(sc);
  CHECK(session.summary.collisions >= 1);
  const auto hit = std::find_if(session.events.begin(), session.events.end(),
                                [](const auto& e) { return e.type == "collision"; });
  REQUIRE(hit != session.events.end());
  CHECK(hit->detail.find("obstacle 5") != std::string::npos);
  // Closing at about 3 m/s from 9 m less the torso's half depth and the arm: the hit comes near t = 2.8 s.
  CHECK(hit->t_s > 2.3);
  CHECK(hit->t_s < 3.2);
  // Clearance: the distance to the moving figure's nearest part, falling to zero at the hit.
  REQUIRE(session.frames.front().clearance_m.has_value());
  CHECK(*session.frames.front().clearance_m > 8.0);
  double least = 1e9;
  for (const auto& f : session.frames) {
    if (f.t_s <= hit->t_s && f.clearance_m) least = std::min(least, *f.clearance_m);
  }
  CHECK(least < 0.05);
}

TEST_CASE("a person walking at the vehicle: the dynamic field keeps clear where the static one barely does",
          "[functional]") {
  // Through the stereo camera with ground-truth point velocities (the object-id pass): eq 13 with the
  // person's velocity sees the closing speed (3 m/s) where the static field sees only the vehicle's own.
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/pedestrian-headon-stereo.json");
  sc.duration_s = 8.0;
  const auto dynamic = pav::trainer::runSession(sc);
  sc.sensor.true_velocities = false;
  const auto stat = pav::trainer::runSession(sc);
  REQUIRE(dynamic.summary.min_clearance_m);
  REQUIRE(stat.summary.min_clearance_m);
  INFO("closest: dynamic " << *dynamic.summary.min_clearance_m << " m, static "
                           << *stat.summary.min_clearance_m << " m");
  CHECK(dynamic.summary.collisions == 0);
  CHECK(*dynamic.summary.min_clearance_m > 1.0);
  CHECK(*stat.summary.min_clearance_m < *dynamic.summary.min_clearance_m - 0.8);
}

TEST_CASE("same scenario, same frames: bit-identical runs", "[functional]") {
  auto sc = headon();
  sc.duration_s = 8.0;
  const auto a = pav::trainer::runSession(sc);
  const auto b = pav::trainer::runSession(sc);
  REQUIRE(a.frames.size() == b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    REQUIRE(a.frames[i].p_WB == b.frames[i].p_WB);
    REQUIRE(a.frames[i].F_rep_B == b.frames[i].F_rep_B);
    REQUIRE(a.frames[i].total.pitch_rad == b.frames[i].total.pitch_rad);
  }
  sc.seed = 2;  // another seed, another cloud
  const auto c = pav::trainer::runSession(sc);
  CHECK(c.frames.back().p_WB != a.frames.back().p_WB);
}

TEST_CASE("the world samples its points inside the boxes, seeded", "[unit]") {
  auto sc = headon();
  const auto w = pav::trainer::buildWorld(sc);
  REQUIRE(w.points_W.size() == 500);
  const auto& o = sc.obstacles[0];
  for (const auto& p : w.points_W)
    REQUIRE(((p - o.center_W).cwiseAbs() - 0.5 * o.size_m).maxCoeff() <= 1e-12);
  sc.obstacles[0].sampling = pav::recordings::ObstacleSpec::Sampling::kSurface;
  for (const auto& p : pav::trainer::buildWorld(sc).points_W) {
    REQUIRE(((p - o.center_W).cwiseAbs() - 0.5 * o.size_m).cwiseAbs().minCoeff() <= 1e-12);  // on a face
  }
  CHECK(pav::trainer::distanceToBoxes(w.boxes, Eigen::Vector3d(8.0, 0.0, 1.0)).value() == Approx(3.0));
  CHECK(pav::trainer::distanceToBoxes(w.boxes, o.center_W).value() == 0.0);
}

namespace {

// The cruise pilot, with its input lost between two times.
class FlakyPilot : public pav::input::Pilot {
 public:
  FlakyPilot(const pav::recordings::Scenario& sc, double lost_s, double back_s)
      : inner_(sc.pilot, sc.vehicle), lost_s_(lost_s), back_s_(back_s) {}
  pav::input::PilotSample sample(std::int64_t tick, double t, const pav::vehicle::VehicleState& s) override {
    auto out = inner_.sample(tick, t, s);
    if (t >= lost_s_ && t < back_s_) {
      out.connected = false;
      out.command = {0.3, 0.3, 0.0, 0.0};  // garbage a dead device might leave behind
    }
    return out;
  }
  pav::input::PilotInfo info() const override { return {"flaky", "", "", ""}; }

 private:
  pav::input::CruisePilot inner_;
  double lost_s_, back_s_;
};

// The points sensor, stale between two times.
class StaleSensor : public pav::trainer::Sensor {
 public:
  StaleSensor(const pav::trainer::World& w, double from, double to) : inner_(w), from_(from), to_(to) {}
  pav::trainer::SensorReading read(std::int64_t tick, double t,
                                   const pav::vehicle::VehicleState& s) override {
    auto r = inner_.read(tick, t, s);
    if (t >= from_ && t < to_) r.valid = false;
    return r;
  }
  std::string name() const override { return "stale"; }

 private:
  pav::trainer::PointsSensor inner_;
  double from_, to_;
};

// A camera at 20 Hz whose captures fail (as a matcher error would) between two times.
class FailingCamera : public pav::trainer::TimedSensor {
 public:
  FailingCamera(const pav::recordings::Scenario& sc, const pav::trainer::World& w, double from, double to)
      : TimedSensor(sc.sensor, sc.physics_hz), inner_(w), from_(from), to_(to) {}
  std::string name() const override { return "failing"; }

 protected:
  void capture(std::int64_t tick, double t, const pav::vehicle::VehicleState& s,
               pav::avoidance::Cloud& out) override {
    out.clear();
    if (t >= from_ && t < to_) {
      out.failed = true;
      return;
    }
    const auto r = inner_.read(tick, t, s);
    out.points_B.assign(r.points_B.begin(), r.points_B.end());
  }

 private:
  pav::trainer::PointsSensor inner_;
  double from_, to_;
};

}  // namespace

TEST_CASE("a failed capture is no data, recorded as a fault, and the next good one resumes", "[functional]") {
  auto sc = headon();
  sc.duration_s = 8.0;
  sc.sensor.rate_hz = 20.0;
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  FailingCamera sensor(sc, world, 4.0, 5.0);  // inside the SOI: the assist is working
  const auto session = pav::trainer::runSession(sc, world, pilot, sensor);
  const auto at = [&](const char* type) {
    const auto e = std::find_if(session.events.begin(), session.events.end(),
                                [&](const auto& ev) { return ev.type == type; });
    return e == session.events.end() ? -1.0 : e->t_s;
  };
  CHECK(at("fault") == Approx(4.0));
  CHECK(at("sensor_fresh") == Approx(5.0));
  CHECK(at("sensor_stale") < 0.0);  // a failure is not staleness
  bool corrected_before = false;
  for (const auto& f : session.frames) {
    if (f.t_s >= 3.5 && f.t_s < 4.0) corrected_before = corrected_before || f.avoidance.pitch_rad != 0.0;
    if (f.t_s >= 4.0 && f.t_s < 5.0) {
      REQUIRE_FALSE(f.sensor_valid);
      REQUIRE(f.avoidance.pitch_rad == 0.0);
    }
  }
  CHECK(corrected_before);
}

TEST_CASE("lost pilot input: level hover hold within one tick, events, and control resumes", "[functional]") {
  auto sc = headon();
  sc.duration_s = 9.0;
  const auto world = pav::trainer::buildWorld(sc);
  FlakyPilot pilot(sc, 1.0, 5.0);
  pav::trainer::PointsSensor sensor(world);
  const auto session = pav::trainer::runSession(sc, world, pilot, sensor);
  std::vector<std::string> types;
  for (const auto& e : session.events) types.push_back(e.type);
  CHECK(std::count(types.begin(), types.end(), "pilot_disconnect") == 1);
  CHECK(std::count(types.begin(), types.end(), "pilot_connect") == 1);
  for (const auto& f : session.frames) {
    if (f.t_s >= 1.0 && f.t_s < 5.0) {
      REQUIRE_FALSE(f.pilot_connected);
      REQUIRE(std::abs(f.pilot.roll_rad) < 0.35);  // the hold's own command, never the stale 0.3/0.3 with 0 N
      REQUIRE(f.pilot.thrust_n > 0.5 * sc.vehicle.mass_kg * sc.vehicle.gravity_mps2);
    }
    if (f.t_s >= 4.5 && f.t_s < 5.0) REQUIRE(f.v_WB_W.norm() < 0.1);  // holding still
  }
  CHECK(session.frames.back().v_WB_W.x() > 0.5);  // control resumed: cruising again
}

TEST_CASE("a stale cloud gives no correction and is recorded", "[functional]") {
  auto sc = headon();
  sc.duration_s = 8.0;
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  StaleSensor sensor(world, 5.0, 6.0);
  const auto session = pav::trainer::runSession(sc, world, pilot, sensor);
  bool stale_event = false;
  for (const auto& e : session.events) stale_event = stale_event || e.type == "sensor_stale";
  CHECK(stale_event);
  for (const auto& f : session.frames) {
    if (f.t_s >= 5.0 && f.t_s < 6.0) {
      REQUIRE_FALSE(f.sensor_valid);
      REQUIRE(f.avoidance.pitch_rad == 0.0);
    }
  }
}

namespace {

/// A component as a lesson checker or haptic law would be: its own frame field and its own event.
struct NearWatch final : pav::trainer::SessionComponent {
  void afterControl(const pav::trainer::TickContext& ctx, const pav::trainer::TickData& d,
                    pav::recordings::Frame& f, pav::trainer::EventSink& events) override {
    // Sensed, not ground truth: what the field saw this tick (none for an empty cloud).
    const bool seen = std::isfinite(d.cloud.closest_m);
    f.extra.push_back(
        {"test.closest_doubled", seen ? std::optional<double>(2.0 * d.cloud.closest_m) : std::nullopt});
    if (seen && d.cloud.closest_m < 3.0 && !warned) {
      warned = true;
      warned_tick = ctx.tick;
      events.emit("test_near", "closer than 3 m");
    }
  }
  bool warned = false;
  std::int64_t warned_tick = -1;
};

}  // namespace

TEST_CASE("a component adds a frame field and an event: in the session, the CSV export and the schema",
          "[functional]") {
  auto sc = headon();
  sc.duration_s = 6.0;
  const auto world = pav::trainer::buildWorld(sc);
  pav::input::CruisePilot pilot(sc.pilot, sc.vehicle);
  pav::trainer::PointsSensor sensor(world);
  NearWatch watch;
  pav::trainer::SessionComponent* const components[] = {&watch};
  auto session = pav::trainer::runSession(sc, world, pilot, sensor, components);
  session.created_utc = "2026-12-15T12:00:00Z";

  REQUIRE(watch.warned);
  const auto near = std::find_if(session.events.begin(), session.events.end(),
                                 [](const auto& e) { return e.type == "test_near"; });
  REQUIRE(near != session.events.end());
  CHECK(near->tick == watch.warned_tick);
  for (const auto& f : session.frames) {
    REQUIRE(f.extra.size() == 1);
    CHECK(f.extra[0].name == "test.closest_doubled");
    if (f.closest_point_m) CHECK(*f.extra[0].value == 2.0 * *f.closest_point_m);
  }

  // The session file carries it and passes the schema; reading it back gives the same frames.
  const std::string text = pav::recordings::sessionJson(session);
  const auto j = nlohmann::json::parse(text);
  const pav::test::SchemaValidator schema;
  INFO(schema.errors(j));
  CHECK(schema.errors(j).empty());
  CHECK(j["frames"][100]["extra"]["test.closest_doubled"].is_number());
  const auto file = std::filesystem::temp_directory_path() / "pav_component_test.json";
  pav::recordings::writeSession(session, file.string());
  const auto back = pav::recordings::readSession(file.string());
  std::filesystem::remove(file);
  REQUIRE(back.frames.size() == session.frames.size());
  for (std::size_t i = 0; i < back.frames.size(); ++i) {
    REQUIRE(pav::recordings::frameDifference(session.frames[i], back.frames[i]).empty());
  }

  // The CSV export has its column, with the value of each frame.
  const std::string csv = pav::recordings::framesCsv(session);
  const auto rows = pav::test::csvRows(csv);
  const auto& header = rows.front();
  const auto column = std::find(header.begin(), header.end(), "test.closest_doubled");
  REQUIRE(column != header.end());
  const auto k = static_cast<std::size_t>(column - header.begin());
  REQUIRE(rows.size() == session.frames.size() + 1);
  for (std::size_t i = 0; i < session.frames.size(); ++i) {
    const auto& v = session.frames[i].extra[0].value;
    INFO("frame " << i << " cell '" << rows[i + 1][k] << "'");
    REQUIRE(rows[i + 1].size() == header.size());
    if (v)
      CHECK(std::stod(rows[i + 1][k]) == Approx(*v).epsilon(1e-12));
    else
      CHECK(rows[i + 1][k].empty());
  }
}

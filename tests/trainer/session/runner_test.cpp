#include "trainer/session/runner.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "input/cruise_pilot.hpp"
#include "recordings/analysis.hpp"
#include "recordings/scenario.hpp"
#include "recordings/schema_validator.hpp"
#include "recordings/session.hpp"
#include "recordings/session_io.hpp"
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
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream cell_stream(line);
    for (std::string cell; std::getline(cell_stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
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

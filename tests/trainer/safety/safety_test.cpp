// The safety suite: the generator, the statistics, replay of its flights and the --jobs merge.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "recordings/analysis/session_read.hpp"
#include "recordings/json/pilot_script.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/polygon.hpp"
#include "recordings/session/session.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/replay.hpp"
#include "trainer/world/world.hpp"
#include "vehicle/vehicle.hpp"

namespace {

using namespace pav;

input::CarelessParams careless() {
  return recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

recordings::ObstacleSpec asBox(const recordings::BuildingSpec& b) {
  recordings::ObstacleSpec o;
  o.center_W = {b.center_W.x(), b.center_W.y(), 0.5 * (b.base_m + b.top_m)};
  o.size_m = {b.size_m.x(), b.size_m.y(), b.top_m - b.base_m};
  return o;
}

// Distance from a point to an axis-aligned box's surface (0 inside).
double toBox(const recordings::ObstacleSpec& o, const Eigen::Vector3d& p) {
  return ((p - o.center_W).cwiseAbs() - 0.5 * o.size_m).cwiseMax(0.0).norm();
}

}  // namespace

TEST_CASE("safety generator: the same seed and index give the same encounter, alone or in a range",
          "[unit]") {
  const auto c = careless();
  const auto range = safety::makeEncounters(7, 20, 18, c);
  for (std::size_t k = 0; k < range.size(); ++k) {
    const auto alone = safety::makeEncounter(7, 20 + k, c);
    REQUIRE(recordings::scenarioJson(alone.scenario) == recordings::scenarioJson(range[k].scenario));
    REQUIRE(alone.pilot.target_W == range[k].pilot.target_W);
    REQUIRE(alone.speed_mps == range[k].speed_mps);
    CHECK(static_cast<std::size_t>(alone.family) == (20 + k) % safety::kFamilyCount);
  }
  // Another seed, other encounters.
  CHECK(recordings::scenarioJson(safety::makeEncounter(8, 20, c).scenario) !=
        recordings::scenarioJson(range[0].scenario));
}

TEST_CASE(
    "safety generator: every encounter is valid, starts outside the field's reach, at a speed below the "
    "braking limit",
    "[unit]") {
  const auto c = careless();
  const double v_lim = std::sqrt(2.0 * 5.0 * 5.0);  // the paper's a_max 5, r_soi 5
  CHECK(safety::brakingLimit_mps(recordings::Scenario{}.field) == Approx(v_lim));
  int families[safety::kFamilyCount] = {};
  for (std::size_t i = 0; i < 40 * safety::kFamilyCount; ++i) {
    const auto e = safety::makeEncounter(1, i, c);
    REQUIRE_NOTHROW(recordings::validate(e.scenario));
    ++families[static_cast<int>(e.family)];
    REQUIRE(e.speed_mps >= 1.0);
    REQUIRE(e.speed_mps < v_lim);
    REQUIRE(e.scenario.initial_velocity_W.norm() == Approx(e.speed_mps));
    REQUIRE(e.pilot.max_tilt_rad == c.max_tilt_rad);  // the careless script's own
    REQUIRE(e.scenario.assist_mode == avoidance::AssistMode::kPaper);
    // No point of any obstacle is in the SOI at the start (r - r_m >= r_soi for the start speed); the wall
    // family flies beside its wall from the start, so only its far end is ahead: it is exempt.
    if (e.family == safety::Family::kWall) continue;
    const double r_m = e.speed_mps * e.speed_mps / (2.0 * 5.0);
    INFO(e.scenario.name);
    REQUIRE(e.scenario.obstacles.size() + e.scenario.city.buildings.size() >= 1);
    for (const auto& o : e.scenario.obstacles) REQUIRE(toBox(o, e.scenario.initial_position_W) - r_m >= 5.0);
    for (const auto& b : e.scenario.city.buildings) {
      const double d = b.prism() ? recordings::distanceToPrism(b.footprint_W, b.base_m, b.top_m,
                                                               e.scenario.initial_position_W)
                                 : toBox(asBox(b), e.scenario.initial_position_W);
      REQUIRE(d - r_m >= 5.0);
    }
  }
  for (int n : families) CHECK(n == 40);
}

TEST_CASE(
    "safety generator: the static obstacles' faces are sampled densely enough that the hull cannot touch a "
    "face between points",
    "[functional]") {
  // The suite once sampled a fixed count of random points per obstacle (at most 6000): on a large building a
  // hole wider than the hull, and a contact the field could not see (high #539 of seed 1). The oracle: spots
  // drawn on every face within the SOI of a hull-touching position, each with the sensor's points near it.
  const auto c = careless();
  const double hull = recordings::Scenario{}.vehicle.arm_radius_m;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked = 0;
  for (std::size_t i = 0; i < 2 * safety::kFamilyCount; ++i) {
    const auto e = safety::makeEncounter(5, i, c);
    const auto world = trainer::buildWorld(e.scenario);
    for (const auto& b : e.scenario.city.buildings) {
      if (b.prism()) continue;  // the prisms' lattice: tests/trainer/world/prism_test.cpp (brute force)
      const recordings::ObstacleSpec o = asBox(b);
      for (int k = 0; k < 40; ++k) {
        // A spot on a random face facing out, and the vehicle's centre a hull's length off it.
        const int axis = static_cast<int>(u(rng) * 3.0) % 3;
        const double sign = axis == 2 || u(rng) < 0.5 ? 1.0 : -1.0;  // no bottom face on the ground
        Eigen::Vector3d spot = o.center_W;
        for (int a = 0; a < 3; ++a) spot[a] += (u(rng) - 0.5) * o.size_m[a];
        spot[axis] = o.center_W[axis] + sign * 0.5 * o.size_m[axis];
        Eigen::Vector3d centre = spot;
        centre[axis] += sign * hull;
        // Another building may stand against this face (a courtyard's corners): skip spots inside one.
        bool covered = false;
        for (const auto& other : e.scenario.city.buildings)
          covered = covered || (&other != &b && toBox(asBox(other), centre) < 1e-9);
        if (covered || centre.z() < hull) continue;
        vehicle::VehicleState state;
        state.p_WB = centre;  // level: the body frame is the world's, moved to the centre
        const auto sensor = trainer::makeSensor(e.scenario, world);
        const auto reading = sensor->read(0, 0.0, state);
        double nearest = 1e9;
        for (const auto& p : reading.points_B) nearest = std::min(nearest, p.cast<double>().norm());
        INFO(e.scenario.name << " building " << b.id << " spot " << spot.transpose());
        // Half a lattice cell's diagonal beside the hull's length: the hull cannot reach the face unseen.
        REQUIRE(nearest <= std::hypot(hull, 0.5 * std::sqrt(2.0) * e.scenario.city.point_spacing_m) + 1e-6);
        ++checked;
      }
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("safety statistics: Wilson intervals as published", "[unit]") {
  // Newcombe (1998), Stat. Med. 17:857, Table I, method 3.
  const auto a = safety::wilson(81, 263);
  CHECK(a.lo == Approx(0.2553).margin(5e-5));
  CHECK(a.hi == Approx(0.3662).margin(5e-5));
  const auto b = safety::wilson(15, 148);
  CHECK(b.lo == Approx(0.0624).margin(5e-5));
  CHECK(b.hi == Approx(0.1605).margin(5e-5));
  const auto z = safety::wilson(0, 20);
  CHECK(z.lo == 0.0);
  CHECK(z.hi == Approx(0.1611).margin(5e-5));
  // Closed form at k = 0: z^2 / (n + z^2).
  const double zz = 1.959963984540054 * 1.959963984540054;
  CHECK(safety::wilson(0, 1000).hi == Approx(zz / (1000 + zz)).epsilon(1e-12));
}

TEST_CASE("safety results survive their text line bit for bit", "[unit]") {
  safety::RunResult r;
  r.index = 12345;
  r.condition = 2;
  r.family = 8;
  r.collisions = 3;
  r.ground_contacts = 1;
  r.min_clearance_m = 0.1 + 0.2;  // not a short decimal
  r.standoff_m = std::nan("");
  r.reversals = 7;
  r.reversals_any = 70;
  r.bounces = 2;
  r.reached = true;
  r.reach_s = 1.0 / 3.0;
  r.nominal_s = 12.000000000000002;
  r.speed_mps = 6.999999999999999;
  const auto back = safety::parseResultLine(safety::resultLine(r));
  CHECK(back.index == r.index);
  CHECK(back.condition == r.condition);
  CHECK(back.min_clearance_m == r.min_clearance_m);
  CHECK(std::isnan(back.standoff_m));
  CHECK(back.reach_s == r.reach_s);
  CHECK(back.nominal_s == r.nominal_s);
  CHECK(back.speed_mps == r.speed_mps);
  CHECK(back.reversals_any == 70);
  CHECK(back.reached);
}

TEST_CASE("safety flights replay bit for bit from their session file, paper, improved and filter",
          "[functional]") {
  const auto c = careless();
  const auto conds = safety::conditions("all", false);
  const auto dir = std::filesystem::temp_directory_path() / "pav_safety_replay";
  std::filesystem::create_directories(dir);
  // One encounter of each family, shortened: the part with the obstacle is where the assists differ.
  for (std::size_t i = 0; i < safety::kFamilyCount; ++i) {
    const auto e = safety::makeEncounter(3, 100 + i, c);
    for (std::size_t k = 1; k < conds.size(); ++k) {
      auto sc = safety::scenarioFor(e, conds[k], {});
      sc.duration_s = std::min(sc.duration_s, 12.0);
      const auto s = safety::fly(e, sc);
      const auto path = (dir / (sc.name + "-" + conds[k].name + ".json")).string();
      recordings::writeSession(s, path);
      const auto back = recordings::readSession(path);
      CHECK(back.scenario.assist_mode == sc.assist_mode);
      const auto r = trainer::replaySession(back);
      INFO(sc.name << " " << conds[k].name << ": " << r.divergence);
      CHECK_FALSE(r.first_divergence.has_value());
      CHECK(r.frames_compared == s.frames.size());
    }
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("pavtrainer safety: --jobs 1 and --jobs 3 write the same bytes", "[functional]") {
  const auto dir = std::filesystem::temp_directory_path() / "pav_safety_jobs";
  std::filesystem::create_directories(dir);
  const auto run = [&](int jobs) {
    const std::string base = (dir / ("j" + std::to_string(jobs))).string();
    const std::string cmd = std::string(PAV_TRAINER_EXE) + " safety --count 10 --seed 5 --mode both --jobs " +
                            std::to_string(jobs) + " --set duration=14 --csv " + base + ".csv --json " +
                            base + ".json > " + base + ".txt";
    REQUIRE(std::system(cmd.c_str()) == 0);
    return slurp(base + ".csv") + slurp(base + ".json") + slurp(base + ".txt");
  };
  const std::string one = run(1), three = run(3);
  CHECK(one.size() > 1000);
  CHECK(one == three);
  std::filesystem::remove_all(dir);
}

TEST_CASE("pavtrainer safety refuses bad options with exit 2, nothing written", "[functional]") {
  const auto dir = std::filesystem::temp_directory_path() / "pav_safety_bad";
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "out.csv").string();
  for (const std::string args :
       {"--count 0", "--jobs 0", "--mode fast", "--seed -1", "--set assist.standoff_m=0.1",
        "--set assist.mode=filter --set assist.brake=20",
        "--set assist.mode=filter --set assist.standoff_m=1", "--set assist.memory_s=-1",
        "--set assist.mode=sideways"}) {
    const std::string cmd =
        std::string(PAV_TRAINER_EXE) + " safety --count 2 " + args + " --csv " + csv + " > /dev/null 2>&1";
    INFO(args);
    const int rc = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(rc) == 2);
    CHECK_FALSE(std::filesystem::exists(csv));
  }
  std::filesystem::remove_all(dir);
}

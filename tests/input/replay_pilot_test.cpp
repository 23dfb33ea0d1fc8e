#include "input/replay_pilot.hpp"

#include <catch2/catch.hpp>

#include "input/cruise_pilot.hpp"
#include "input/timeline_pilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

using namespace pav::input;

TEST_CASE("replay: the sample at or before each tick, disconnected after the end", "[unit]") {
  std::vector<ReplaySample> rec(3);
  rec[0] = {0, {0.1, 0, 0, 30}, {0.1, 0, 0, 0}, true};
  rec[1] = {5, {0.2, 0, 0, 31}, {0.2, 0, 0, 0}, false};
  rec[2] = {10, {0.3, 0, 0, 32}, {0.3, 0, 0, 0}, true};
  ReplayPilot r(rec, {"joystick", "Pad", "abc", "m"});
  const pav::vehicle::VehicleState s;
  CHECK(r.sample(0, 0, s).command.roll_rad == 0.1);
  CHECK(r.sample(4, 0, s).command.roll_rad == 0.1);
  CHECK_FALSE(r.sample(7, 0, s).connected);  // a recorded disconnect replays as one
  CHECK(r.sample(10, 0, s).command.thrust_n == 32);
  CHECK_FALSE(r.sample(11, 0, s).connected);         // the recording is over
  CHECK(r.sample(0, 0, s).command.roll_rad == 0.1);  // a new run starts over
  CHECK(r.info().type == "replay");
  CHECK(r.info().device_name == "Pad");
  rec[2].tick = 5;
  CHECK_THROWS_WITH(ReplayPilot(rec, {}), Catch::Contains("frames[2].tick = 5"));
  CHECK_THROWS(ReplayPilot({}, {}));
}

TEST_CASE("replay of raw axes through a new shaping", "[unit]") {
  const pav::vehicle::CommandLimits lim;
  std::vector<ReplaySample> rec{{0, {}, {0.5, -1.0, 0.0, 0.0}, true}};
  ReplayPilot linear(rec, {}, ReplaySource::kRaw, StickShaping::linear(), lim, 39.2);
  const auto c = linear.sample(0, 0, {}).command;
  CHECK(c.roll_rad == Approx(0.5 * lim.max_tilt_rad));
  CHECK(c.pitch_rad == Approx(-lim.max_tilt_rad));
  StickShaping gamepad;  // default: inverted Y, deadzone, expo
  ReplayPilot shaped(rec, {}, ReplaySource::kRaw, gamepad, lim, 39.2);
  CHECK(shaped.sample(0, 0, {}).command.pitch_rad == Approx(lim.max_tilt_rad));
  CHECK(shaped.sample(0, 0, {}).command.roll_rad ==
        Approx(shapeCommand(rec[0].raw, gamepad, lim, 39.2).roll_rad));
}

TEST_CASE("replaying a session's pilot commands reproduces the session bit for bit", "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = 6.0;
  const auto world = pav::trainer::buildWorld(sc);
  // A timeline with a lost-input stretch in the middle would be ideal; the cruise pilot with its state
  // feedback is the harder case for a replay (open loop against the recorded closed loop).
  CruisePilot cruise(sc.pilot, sc.vehicle);
  pav::trainer::PointsSensor sensor(world);
  const auto original = pav::trainer::runSession(sc, world, cruise, sensor);
  std::vector<ReplaySample> rec;
  for (const auto& f : original.frames) rec.push_back({f.tick, f.pilot, f.pilot_raw, f.pilot_connected});
  ReplayPilot replay(rec, {original.pilot, "", "", ""});
  pav::trainer::PointsSensor sensor2(world);
  const auto again = pav::trainer::runSession(sc, world, replay, sensor2);
  REQUIRE(again.frames.size() == original.frames.size());
  for (std::size_t i = 0; i < again.frames.size(); ++i) {
    REQUIRE(again.frames[i].p_WB == original.frames[i].p_WB);
    REQUIRE(again.frames[i].total.pitch_rad == original.frames[i].total.pitch_rad);
  }
  CHECK(again.pilot == "replay");
}

#include "trainer/session/replay.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

pav::recordings::Session recorded(double duration_s) {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = duration_s;
  return pav::trainer::runSession(sc);
}

}  // namespace

TEST_CASE("replay re-flies a session bit for bit", "[functional]") {
  const auto s = recorded(10.0);
  const auto r = pav::trainer::replaySession(s);
  CHECK_FALSE(r.first_divergence.has_value());
  CHECK(r.frames_compared == s.frames.size());
}

TEST_CASE("replay names the first divergence", "[functional]") {
  auto s = recorded(6.0);
  s.frames[400].pilot.pitch_rad += 1e-3;  // a different stick input at frame 400...
  const auto r = pav::trainer::replaySession(s);
  REQUIRE(r.first_divergence.has_value());
  // ...is flown (the replay feeds the recorded input), so the pilot field matches and the first field to
  // differ is the total command of that same frame.
  CHECK(*r.first_divergence == 400);
  CHECK_THAT(r.divergence, Catch::Contains("frame 400") && Catch::Contains("total: recorded"));
  auto t = recorded(6.0);
  t.frames[100].p_WB.x() = 99.0;  // a tampered state
  const auto r2 = pav::trainer::replaySession(t);
  REQUIRE(r2.first_divergence.has_value());
  CHECK(*r2.first_divergence == 100);
  CHECK_THAT(r2.divergence, Catch::Contains("position"));
}

TEST_CASE("what-if: the same pilot inputs with another mu", "[functional]") {
  const auto s = recorded(12.0);
  const auto r = pav::trainer::replaySession(s, {"field.mu=60"});
  CHECK(r.session.scenario.field.mu == 60.0);
  CHECK(r.session.overrides == std::vector<std::string>{"field.mu=60"});
  // The recorded inputs are fed back open loop; a stronger field keeps the vehicle further off.
  CHECK(*r.session.summary.metrics.min_separation_m > *s.summary.metrics.min_separation_m);
  for (std::size_t i = 0; i < s.frames.size(); i += 97)
    REQUIRE(r.session.frames[i].pilot.pitch_rad == s.frames[i].pilot.pitch_rad);
  REQUIRE_THROWS_AS(pav::trainer::replaySession(s, {"field.mu=-3"}), pav::recordings::ConfigError);
  REQUIRE_THROWS_WITH(pav::trainer::replaySession(s, {"feld.mu=3"}), Catch::Contains("feld"));
}

TEST_CASE("an experiment session (Section VI, nobody flying) replays bit for bit from its file",
          "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/experiment-left-right.json");
  sc.duration_s = 3.0;
  const auto world = pav::trainer::buildWorld(sc);
  const auto sensor = pav::trainer::makeSensor(sc, world);
  const auto s = pav::trainer::runOpticalAxes(sc, world, *sensor);
  const auto path = (std::filesystem::temp_directory_path() / "pav-replay-experiment.json").string();
  pav::recordings::writeSession(s, path);
  const auto back = pav::recordings::readSession(path);
  const auto r = pav::trainer::replaySession(back);
  INFO(r.divergence);
  CHECK_FALSE(r.first_divergence.has_value());
  CHECK(r.frames_compared == s.frames.size());
  CHECK(r.session.pilot == std::string(pav::trainer::kNoPilot));
  std::filesystem::remove(path);
}

TEST_CASE("committed fixtures recorded by earlier versions replay bit for bit", "[functional]") {
  // tests/fixtures/sessions/README.md says what each one shows.
  const auto file = GENERATE(as<std::string>{}, "headon-points-3.5s.json", "headon-careless-3.5s.json",
                             "pedestrian-stereo-1.5s.json", "experiment-forward-backward-4s.json");
  INFO(file);
  const auto s = pav::recordings::readSession(std::string(PAV_SOURCE_DIR "/tests/fixtures/sessions/") + file);
  REQUIRE(s.frames.size() > 50);
  const auto r = pav::trainer::replaySession(s);
  INFO(r.divergence);
  CHECK_FALSE(r.first_divergence.has_value());
  CHECK(r.frames_compared == s.frames.size());
  CHECK(r.session.events.size() == s.events.size());
  for (std::size_t i = 0; i < std::min(s.events.size(), r.session.events.size()); ++i) {
    CHECK(r.session.events[i].type == s.events[i].type);
    CHECK(r.session.events[i].tick == s.events[i].tick);
  }
}

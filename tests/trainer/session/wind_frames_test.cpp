// The per-frame wind record: a session with a wind section writes the wind acting on the body
// (mean + gust, world frame) as frame fields wind.x, wind.y, wind.z; they equal the wind model evaluated on
// its own at the frame's physics tick, the session replays bit for bit, and a session without wind has none.
#include <catch2/catch.hpp>
#include <string>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/replay.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/wind.hpp"

namespace {

std::optional<double> extra(const pav::recordings::Frame& f, const std::string& name) {
  for (const auto& e : f.extra)
    if (e.name == name) return e.value;
  return std::nullopt;
}

}  // namespace

TEST_CASE("wind frames: the recorded wind is the wind model's at that tick, and replays bit for bit",
          "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/gusty-street.json");
  sc.duration_s = 4.0;
  REQUIRE(sc.wind.gusts);
  const auto s = pav::trainer::runSession(sc);
  REQUIRE(s.frames.size() > 100);

  // The model on its own: stepped once per physics tick from the start; a frame at tick k records the wind
  // the step from k applies (what step() returns at its (k+1)-th call).
  pav::trainer::WindModel model(sc.wind, sc.seed, 1.0 / sc.physics_hz);
  std::int64_t tick = 0;
  Eigen::Vector3d w = model.step();
  double gust_max = 0.0;
  for (const auto& f : s.frames) {
    while (tick < f.tick) {
      w = model.step();
      ++tick;
    }
    INFO("tick " << f.tick);
    REQUIRE(extra(f, "wind.x"));
    REQUIRE(*extra(f, "wind.x") == w.x());
    REQUIRE(*extra(f, "wind.y") == w.y());
    REQUIRE(*extra(f, "wind.z") == w.z());
    gust_max = std::max(gust_max, (w - sc.wind.mean_W).norm());
  }
  CHECK(gust_max > 0.1);  // the gusts are in it, not only the mean

  const auto r = pav::trainer::replaySession(s);
  CHECK_FALSE(r.first_divergence.has_value());
  CHECK(r.frames_compared == s.frames.size());
}

TEST_CASE("wind frames: a mean wind alone is recorded as it is, no wind, no fields", "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = 1.0;
  const auto still = pav::trainer::runSession(sc);
  for (const auto& f : still.frames) REQUIRE_FALSE(extra(f, "wind.x"));
  sc.wind.mean_W = Eigen::Vector3d(1.5, -2.0, 0.25);
  const auto windy = pav::trainer::runSession(sc);
  for (const auto& f : windy.frames) {
    REQUIRE(*extra(f, "wind.x") == 1.5);
    REQUIRE(*extra(f, "wind.y") == -2.0);
    REQUIRE(*extra(f, "wind.z") == 0.25);
  }
}

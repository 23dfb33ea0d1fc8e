#include "trainer/session/scenario_components.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "trainer/session/runner.hpp"

namespace {

using pav::trainer::scenarioComponents;

}  // namespace

TEST_CASE("scenarioComponents: an assist always, the wind's fields with wind, the monitor with an airspace",
          "[functional]") {
  pav::recordings::Scenario sc;
  const pav::trainer::World world = pav::trainer::buildWorld(sc);
  {
    pav::trainer::OdePlant plant(sc, world);
    const auto c = scenarioComponents(sc, world, plant);
    CHECK(c.assist != nullptr);
    CHECK(c.components.empty());
  }
  sc.wind.mean_W = {2.0, 0.0, 0.0};
  {
    pav::trainer::OdePlant plant(sc, world);
    CHECK(scenarioComponents(sc, world, plant).components.size() == 1);
    pav::trainer::TripodPlant tripod(sc);  // no wind on a tripod
    CHECK(scenarioComponents(sc, world, tripod).components.empty());
  }
  sc.airspace.route_W = {{0.0, 0.0, 1.0}, {20.0, 0.0, 1.0}};
  pav::trainer::OdePlant plant(sc, world);
  CHECK(scenarioComponents(sc, world, plant).components.size() == 2);
  for (const auto mode : {pav::avoidance::AssistMode::kImproved, pav::avoidance::AssistMode::kFilter}) {
    sc.assist_mode = mode;
    CHECK(scenarioComponents(sc, world, plant).assist != nullptr);
  }
}

TEST_CASE("a windy session records the wind in every frame, after the assist's fields", "[functional]") {
  pav::recordings::Scenario sc;
  sc.duration_s = 0.5;
  sc.wind.mean_W = {1.5, -0.5, 0.0};
  sc.assist_mode = pav::avoidance::AssistMode::kImproved;
  const auto session = pav::trainer::runSession(sc);
  REQUIRE_FALSE(session.frames.empty());
  for (const auto& f : session.frames) {
    std::vector<std::string> names;
    for (const auto& e : f.extra) names.push_back(e.name);
    CHECK(names == std::vector<std::string>{"assist.n_memory", "assist.authority", "assist.ground", "wind.x",
                                            "wind.y", "wind.z"});
  }
}

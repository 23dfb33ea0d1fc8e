// The urban sections of a scenario (city, wind, airspace, traffic): they read, round-trip through the header,
// and bad values fail naming file, field and value.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recordings/json/bad_scenario.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pav_urban_test_" + name + ".json");
  std::ofstream(path) << text;
  return path.string();
}

const char* kCity = R"({
  "city": {"points": {"spacing": 0.75, "range": 12},
           "buildings": [{"id": 5, "center": [10, 0], "size": [4, 6], "top": 12}],
           "grid": {"blocks": [100, 100], "block": [40, 30], "street": 15, "seed": 9, "vacancy": 0.2,
                    "height": {"distribution": "lognormal", "median": 30, "sigma": 0.6, "min": 6, "max": 200}}},
  "wind": {"mean": [3, -1, 0], "gusts": {"w20": 6, "altitude": 30}},
  "airspace": {"airways": [{"name": "A1", "polyline": [[0, 0], [100, 0], [100, 80]], "half_width": 6,
                            "floor": 20, "ceiling": 60, "two_way": false, "speed_limit": 12}],
               "layers": [{"headings": [0, 180], "floor": 20, "ceiling": 40},
                          {"headings": [180, 360], "floor": 40, "ceiling": 60}],
               "gates": [{"center": [50, 0, 30], "size": [10, 8], "heading": 90, "order": 1}],
               "geofences": [{"name": "stadium", "polygon": [[200, 200], [260, 200], [230, 250]],
                              "ceiling": 120, "active": [10, 100]}],
               "separation": {"horizontal": 20, "vertical": 8, "lookahead": 15}},
  "traffic": {"seed": 4, "pavs": [{"id": 900, "spawn": 5, "route": [[0, 0, 30, 6], [100, 0, 30, 6]]}],
              "flows": [{"airway": "A1", "count": 5, "interval": 10, "speed": 9}]}
})";

}  // namespace

TEST_CASE("urban sections read and round-trip through the resolved scenario", "[functional]") {
  const auto path = writeTemp("ok", kCity);
  const auto sc = pav::recordings::loadScenario(path);
  REQUIRE(sc.city.buildings.size() == 1);
  REQUIRE(sc.city.buildings[0].id == 5);
  REQUIRE(sc.city.grid.blocks_x == 100);
  REQUIRE(sc.city.grid.height.kind == pav::recordings::HeightDistribution::Kind::kLognormal);
  REQUIRE(sc.city.point_spacing_m == 0.75);
  REQUIRE(sc.wind.gusts);
  REQUIRE(sc.wind.mean_W == Eigen::Vector3d(3, -1, 0));
  REQUIRE(sc.airspace.airways.size() == 1);
  REQUIRE_FALSE(sc.airspace.airways[0].two_way);
  REQUIRE(sc.airspace.layers.size() == 2);
  REQUIRE(sc.airspace.gates[0].size_m == Eigen::Vector2d(10, 8));
  REQUIRE(sc.airspace.geofences[0].active_from_s == 10.0);
  REQUIRE(sc.airspace.separation.horizontal_m == 20.0);
  REQUIRE(sc.traffic.pavs[0].route.size() == 2);
  REQUIRE(sc.traffic.flows[0].count == 5);
  // The header's copy reads back to the same scenario, and a scenario without these sections writes none.
  const auto again = writeTemp("again", pav::recordings::scenarioJson(sc));
  REQUIRE(pav::recordings::scenarioJson(pav::recordings::loadScenario(again)) ==
          pav::recordings::scenarioJson(sc));
  const auto plain = nlohmann::json::parse(pav::recordings::scenarioJson(pav::recordings::Scenario{}));
  REQUIRE_FALSE(plain.contains("city"));
  REQUIRE_FALSE(plain.contains("wind"));
  REQUIRE_FALSE(plain.contains("airspace"));
  REQUIRE_FALSE(plain.contains("traffic"));
}

TEST_CASE("bad urban sections fail with file, field and value", "[functional]") {
  struct Case {
    const char *name, *text, *field, *value;
  };
  const Case cases[] = {
      {"top_below_base",
       R"({"city": {"buildings": [{"center": [0, 0], "size": [5, 5], "base": 10, "top": 8}]}})",
       "city.buildings[0].top", "8"},
      {"bad_size", R"({"city": {"buildings": [{"center": [0, 0], "size": [5, -1]}]}})",
       "city.buildings[0].size[1]", "-1"},
      {"dup_building",
       R"({"obstacles": [{"id": 3}], "city": {"buildings": [{"id": 3, "center": [0, 9], "size": [1, 1]}]}})",
       "city.buildings[0].id", "3"},
      {"grid_blocks", R"({"city": {"grid": {"blocks": [0, 4]}}})", "city.grid.blocks", "[0,4]"},
      {"grid_street", R"({"city": {"grid": {"blocks": [3, 4], "street": 0}}})", "city.grid.street", "0"},
      {"grid_height", R"({"city": {"grid": {"blocks": [3, 4], "height": {"distribution": "pareto"}}}})",
       "city.grid.height.distribution", "pareto"},
      {"grid_minmax", R"({"city": {"grid": {"blocks": [3, 4], "height": {"min": 50, "max": 20}}}})",
       "city.grid.height.max", "20"},
      {"grid_ids", R"({"obstacles": [{"id": 100005}], "city": {"grid": {"blocks": [3, 4]}}})",
       "city.grid.first_id", "100000"},
      {"grid_vacancy", R"({"city": {"grid": {"blocks": [3, 4], "vacancy": 1.5}}})", "city.grid.vacancy",
       "1.5"},
      {"point_range",
       R"({"field": {"r_soi": 8}, "city": {"points": {"range": 5}, "grid": {"blocks": [1, 1]}}})",
       "city.points.range", "5"},
      {"wind_mean", R"({"wind": {"mean": [300, 0, 0]}})", "wind.mean[0]", "300"},
      {"wind_key", R"({"wind": {"gusts": {"spectrum": "von karman"}}})", "wind.gusts.spectrum", "von karman"},
      {"airway_short", R"({"airspace": {"airways": [{"polyline": [[0, 0]]}]}})",
       "airspace.airways[0].polyline", "1"},
      {"airway_ceiling",
       R"({"airspace": {"airways": [{"polyline": [[0, 0], [1, 0]], "floor": 30, "ceiling": 20}]}})",
       "airspace.airways[0].ceiling", "20"},
      {"airway_point", R"({"airspace": {"airways": [{"polyline": [[0, 0], [1, "x"]]}]}})",
       "airspace.airways[0].polyline[1][1]", "\"x\""},
      {"layer_band", R"({"airspace": {"layers": [{"headings": [0, 400]}]}})",
       "airspace.layers[0].headings[1]", "400"},
      {"gate_order",
       R"({"airspace": {"gates": [{"center": [0, 0, 5], "order": 2}, {"center": [9, 0, 5], "order": 2}]}})",
       "airspace.gates[1].order", "2"},
      {"fence_flat", R"({"airspace": {"geofences": [{"polygon": [[0, 0], [1, 1], [2, 2]]}]}})",
       "airspace.geofences[0].polygon", "[[0.0,0.0]"},
      {"fence_window",
       R"({"airspace": {"geofences": [{"polygon": [[0, 0], [1, 0], [0, 1]], "active": [5, 5]}]}})",
       "airspace.geofences[0].active", "[5.0,5.0]"},
      {"flow_airway", R"({"traffic": {"flows": [{"airway": "Z9"}]}})", "traffic.flows[0].airway", "Z9"},
      {"route_speed", R"({"traffic": {"pavs": [{"route": [[0, 0, 5, 3], [9, 0, 5, 0]]}]}})",
       "traffic.pavs[0].route[1][3]", "0"},
      {"footprint_bowtie", R"({"city": {"buildings": [{"footprint": [[0, 0], [10, 10], [10, 0], [0, 6]]}]}})",
       "city.buildings[0].footprint", "cross"},
      {"footprint_short", R"({"city": {"buildings": [{"footprint": [[0, 0], [10, 10]]}]}})",
       "city.buildings[0].footprint", "three vertices"},
      {"footprint_flat", R"({"city": {"buildings": [{"footprint": [[0, 0], [5, 5], [10, 10]]}]}})",
       "city.buildings[0].footprint", "no area"},
      {"footprint_and_size",
       R"({"city": {"buildings": [{"footprint": [[0, 0], [5, 0], [0, 5]], "size": [5, 5]}]}})",
       "city.buildings[0].footprint", "not both"},
      {"footprint_point", R"({"city": {"buildings": [{"footprint": [[0, 0], [5, 0], [0, "y"]]}]}})",
       "city.buildings[0].footprint[2][1]", "\"y\""},
      {"pad_origin", R"({"airspace": {"vertiports": [{"name": "A", "center": [0, 0, 0]}], "origin": "B"}})",
       "airspace.origin", "B"},
      {"pad_size", R"({"airspace": {"vertiports": [{"center": [0, 0, 0], "size": [0, 4]}]}})",
       "airspace.vertiports[0].size[0]", "0"},
      {"pad_below", R"({"airspace": {"vertiports": [{"center": [0, 0, -2]}]}})",
       "airspace.vertiports[0].center[2]", "-2"},
      {"pad_name",
       R"({"airspace": {"vertiports": [{"name": "A", "center": [0, 0, 0]}, {"name": "A", "center": [9, 0, 0]}]}})",
       "airspace.vertiports[1].name", "A"},
      {"landing_speed",
       R"({"airspace": {"vertiports": [{"center": [0, 0, 0]}], "landing": {"rest_speed": 0}}})",
       "airspace.landing.rest_speed", "0"},
  };
  pav::test::requireBadScenarios(cases, writeTemp);
}

TEST_CASE("footprint buildings and vertiports read, round-trip through the header, and are absent otherwise",
          "[functional]") {
  const auto path = writeTemp("pads", R"({
  "city": {"buildings": [{"id": 7, "footprint": [[0, 0], [0, 20], [8, 20], [8, 8], [20, 8], [20, 0]],
                          "top": 15}]},
  "airspace": {"vertiports": [{"name": "A", "center": [30, 0, 0]}, {"center": [4, 4, 15], "size": [6, 5],
                                                                     "heading": 45}],
               "origin": "A", "destination": "pad2", "landing": {"max_touchdown_speed": 0.6}}
})");
  const auto sc = pav::recordings::loadScenario(path);
  REQUIRE(sc.city.buildings.size() == 1);
  const auto& b = sc.city.buildings[0];
  REQUIRE(b.prism());
  REQUIRE(b.footprint_W.size() == 6);
  REQUIRE(b.center_W == Eigen::Vector2d(10, 10));  // its bounds
  REQUIRE(b.size_m == Eigen::Vector2d(20, 20));
  REQUIRE(sc.airspace.vertiports.size() == 2);
  REQUIRE(sc.airspace.vertiports[1].name == "pad2");
  REQUIRE(sc.airspace.vertiports[1].heading_deg == 45.0);
  REQUIRE(sc.airspace.landing.max_touchdown_mps == 0.6);
  const auto again = writeTemp("pads-again", pav::recordings::scenarioJson(sc));
  REQUIRE(pav::recordings::scenarioJson(pav::recordings::loadScenario(again)) ==
          pav::recordings::scenarioJson(sc));
  // Boxes write no footprint; an airspace without pads writes no vertiports keys (old headers' bytes).
  auto boxes = sc;
  boxes.city.buildings[0].footprint_W.clear();
  boxes.airspace.vertiports.clear();
  boxes.airspace.origin.clear();
  boxes.airspace.destination.clear();
  boxes.airspace.gates.push_back({});
  const auto j = nlohmann::json::parse(pav::recordings::scenarioJson(boxes));
  REQUIRE_FALSE(j["city"]["buildings"][0].contains("footprint"));
  REQUIRE(j["city"]["buildings"][0].contains("size"));
  REQUIRE_FALSE(j["airspace"].contains("vertiports"));
  REQUIRE_FALSE(j["airspace"].contains("landing"));
}

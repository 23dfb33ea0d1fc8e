// Real sessions against the published JSON Schema, with a real validator (valijson).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/session.hpp"
#include "schema_validator.hpp"
#include "trainer/session/runner.hpp"

using pav::test::SchemaValidator;

TEST_CASE("a real head-on session validates against session-v1.schema.json", "[functional]") {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  sc.duration_s = 10.0;
  auto session = pav::trainer::runSession(sc);
  session.created_utc = "2026-12-12T09:00:00Z";
  const auto j = nlohmann::json::parse(pav::recordings::sessionJson(session));
  const SchemaValidator v;
  INFO(v.errors(j));
  CHECK(v.errors(j).empty());
  REQUIRE(j["events"].size() > 0);

  SECTION("and the schema rejects what is wrong (the validator is not vacuous)") {
    auto bad = j;
    bad["frames"][3]["n_in_soi"] = -1;
    CHECK_FALSE(v.errors(bad).empty());
    bad = j;
    bad["header"]["format_version"] = 2;
    CHECK_FALSE(v.errors(bad).empty());
    bad = j;
    bad["frames"][0]["surprise"] = 1;
    CHECK_FALSE(v.errors(bad).empty());
    bad = j;
    bad["events"][0]["type"] = "Explosion!";  // component types are free, but lower_snake
    CHECK_FALSE(v.errors(bad).empty());
  }
}

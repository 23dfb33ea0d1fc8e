// An experiment's or a lesson's "sagat" block read into fly's --sagat and --sagat-queries texts (which
// parseSagatOptions reads back as the same plan), and every way a block can be wrong named by file, field
// and value.
#include "recordings/json/detail/sagat_json.hpp"

#include <catch2/catch.hpp>

#include "recordings/analysis/lesson.hpp"
#include "recordings/session/sagat.hpp"
#include "support/config_error_of.hpp"

using namespace pav::recordings;
using nlohmann::json;

TEST_CASE("a sagat block: times or seeded draws, and queries, as fly's options", "[unit]") {
  const auto given = detail::sagatBlockOptions(json::parse(R"({"times_s": [10, 20.5], "queries": ["gate"]})"),
                                               "x.json", "sagat");
  CHECK(given == std::make_pair(std::string("10,20.5"), std::string("gate")));
  const auto plan = parseSagatOptions(given.first, given.second);
  CHECK(plan.times_s == std::vector<double>{10, 20.5});
  const auto drawn = detail::sagatBlockOptions(
      json::parse(R"({"random": {"count": 3, "min_s": 5, "max_s": 9.25}})"), "x.json", "sagat");
  CHECK(drawn.first == "random:3:5:9.25");
  CHECK(drawn.second.empty());
  CHECK(parseSagatOptions(drawn.first, "").random_count == 3);
}

TEST_CASE("a sagat block that is wrong: the file, field and value named", "[unit]") {
  const auto err = [](const std::string& text) {
    return pav::test::configErrorOf(
        [&] { return detail::sagatBlockOptions(json::parse(text), "x.json", "sagat"); });
  };
  CHECK_THAT(err("[1]"), Catch::StartsWith("x.json: sagat = "));
  CHECK_THAT(err("{}"), Catch::Contains("must give either times_s"));
  CHECK_THAT(err(R"({"times_s": [1], "random": {"count": 1, "min_s": 0, "max_s": 1}})"),
             Catch::Contains("must give either times_s"));
  CHECK_THAT(err(R"({"times_s": []})"), Catch::StartsWith("x.json: sagat.times_s = "));
  CHECK_THAT(err(R"({"times_s": [1, -2]})"),
             Catch::StartsWith("x.json: sagat.times_s[1] = -2: must be a time"));
  CHECK_THAT(err(R"({"times_s": [3, 3]})"), Catch::StartsWith("x.json: sagat.times_s[1] = 3: must be after"));
  CHECK_THAT(err(R"({"random": {"count": 0, "min_s": 0, "max_s": 1}})"),
             Catch::StartsWith("x.json: sagat.random.count = 0: must be an integer in [1, 100]"));
  CHECK_THAT(err(R"({"random": {"count": 2, "min_s": 5, "max_s": 1}})"),
             Catch::StartsWith("x.json: sagat.random.max_s = 1"));
  CHECK_THAT(err(R"({"random": {"count": 2, "min_s": 5}})"),
             Catch::StartsWith("x.json: sagat.random.max_s = "));
  CHECK_THAT(err(R"({"times_s": [1], "queries": ["wall"]})"),
             Catch::StartsWith("x.json: sagat.queries[0] = \"wall\": must be obstacle"));
  CHECK_THAT(err(R"({"times_s": [1], "queries": ["gate", "gate"]})"), Catch::Contains("is listed twice"));
  CHECK_THAT(err(R"({"times_s": [1], "when": "now"})"), Catch::StartsWith("x.json: sagat.when = "));
}

TEST_CASE("a lesson's sagat block: read with the lesson, refused with its file named", "[unit]") {
  const std::string base = R"({"format": "pavtrainer-lesson", "name": "l", "order": 1, "title": "t",
    "trains": "x", "task": "y", "scenario": "lesson-first-gates", "time_limit": 25.0, )";
  const auto l = lessonFromJson(base + R"("sagat": {"times_s": [4, 12]}})", "l.json");
  CHECK(l.sagat == "4,12");
  const std::string e = pav::test::configErrorOf(
      [&] { return lessonFromJson(base + R"("sagat": {"times_s": ["soon"]}})", "l.json"); });
  CHECK_THAT(e, Catch::StartsWith("l.json: sagat.times_s[0] = \"soon\": must be a time"));
}

// SAGAT scoring against its written rules at their edges, the distance ladder against brute force over
// random truths, the probe plans fly and the files give, and the session's sagat block written, added (before
// or after a tlx block), read back and refused when edited.
#include "recordings/session/sagat.hpp"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "recordings/scenario/config_error.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"
#include "session_files.hpp"
#include "support/config_error_of.hpp"

using namespace pav::recordings;
namespace fs = std::filesystem;
using K = SagatAnswer::Kind;

namespace {

SagatItem item(SagatQuery q, std::optional<double> d, std::optional<double> b, K kind, double ad = 0,
               double ab = 0) {
  SagatItem it;
  it.query = q;
  it.truth = {d, b};
  it.answer.kind = kind;
  it.answer.distance_m = ad;
  it.answer.bearing_deg = ab;
  return it;
}

using pav::test::slurp;

fs::path tmp(const std::string& name) {
  return pav::test::scratchFolder("pav_sagat_test.") / name;
}

Sagat twoProbes() {
  Sagat g;
  g.source = "model";
  SagatProbe a;
  a.tick = 200;
  a.t_s = 0.2;
  a.items = {item(SagatQuery::kObstacle, 12.0, 80.0, K::kValue, 10.0, 90.0),    // right
             item(SagatQuery::kTraffic, std::nullopt, std::nullopt, K::kNone),  // right: none within range
             item(SagatQuery::kGate, 30.0, std::nullopt, K::kUnknown)};         // wrong: don't know
  SagatProbe b;
  b.tick = 500;
  b.t_s = 0.5;
  b.items = {item(SagatQuery::kAltitude, 20.0, std::nullopt, K::kValue, 30.0)};  // wrong: 50 % off
  g.probes = {a, b};
  return g;
}

}  // namespace

TEST_CASE("SAGAT distances: right within 25 % or 2 m, whichever is more, a bearing within 30 degrees",
          "[unit]") {
  using Q = SagatQuery;
  CHECK(sagatCorrect(item(Q::kGate, 100.0, {}, K::kValue, 125.0)));
  CHECK(sagatCorrect(item(Q::kGate, 100.0, {}, K::kValue, 75.0)));
  CHECK_FALSE(sagatCorrect(item(Q::kGate, 100.0, {}, K::kValue, 125.5)));
  CHECK_FALSE(sagatCorrect(item(Q::kGate, 100.0, {}, K::kValue, 74.5)));
  CHECK(sagatCorrect(item(Q::kAltitude, 1.0, {}, K::kValue, 3.0)));  // the 2 m floor near the ground
  CHECK_FALSE(sagatCorrect(item(Q::kAltitude, 1.0, {}, K::kValue, 3.5)));
  // The bearing across north: 350 against 15 is 25 degrees apart.
  CHECK(sagatCorrect(item(Q::kObstacle, 10.0, 350.0, K::kValue, 10.0, 15.0)));
  CHECK(sagatCorrect(item(Q::kObstacle, 10.0, 60.0, K::kValue, 10.0, 30.0)));
  CHECK_FALSE(sagatCorrect(item(Q::kObstacle, 10.0, 61.0, K::kValue, 10.0, 30.0)));
  CHECK_FALSE(sagatCorrect(item(Q::kTraffic, 10.0, 180.0, K::kValue, 10.0, 0.0)));
  // Right bearing, wrong distance: wrong; a bearing not scored (steeply above): the distance decides.
  CHECK_FALSE(sagatCorrect(item(Q::kObstacle, 10.0, 30.0, K::kValue, 20.0, 30.0)));
  CHECK(sagatCorrect(item(Q::kObstacle, 10.0, std::nullopt, K::kValue, 10.0, 270.0)));
  // Nothing within range: only "none" is right; "none" against a thing in range is wrong; don't know is
  // wrong.
  CHECK(sagatCorrect(item(Q::kTraffic, std::nullopt, std::nullopt, K::kNone)));
  CHECK_FALSE(sagatCorrect(item(Q::kTraffic, std::nullopt, std::nullopt, K::kValue, 1000.0, 0.0)));
  CHECK_FALSE(sagatCorrect(item(Q::kTraffic, 900.0, 0.0, K::kNone)));
  CHECK_FALSE(sagatCorrect(item(Q::kAltitude, 20.0, std::nullopt, K::kUnknown)));
  CHECK(bearingDifference_deg(10, 350) == Approx(20));
  CHECK(bearingDifference_deg(350, 10) == Approx(-20));
  CHECK(bearingDifference_deg(180, 0) == Approx(180));
  CHECK(bearingDifference_deg(0, 180) == Approx(180));  // (-180, 180]
}

TEST_CASE("every truth in range has a ladder step and a clock hour that score right (brute force)",
          "[unit]") {
  const auto& ladder = sagatDistanceLadder();
  REQUIRE(ladder.front() == 1.0);
  REQUIRE(ladder.back() == kSagatRange_m);
  CHECK(std::is_sorted(ladder.begin(), ladder.end()));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> logd(std::log(0.01), std::log(kSagatRange_m)), bearing(0, 360);
  for (int i = 0; i < 20000; ++i) {
    const double d = std::exp(logd(rng)), b = bearing(rng);
    bool some = false;
    for (const double step : ladder)
      for (int h = 0; h < 12 && !some; ++h)
        some = sagatCorrect(item(SagatQuery::kObstacle, d, b, K::kValue, step, h * kSagatClockStep_deg));
    INFO("truth " << d << " m at " << b << " deg");
    REQUIRE(some);
  }
}

TEST_CASE("the score is the share of items answered right, over all probes or one query", "[unit]") {
  const Sagat g = twoProbes();
  CHECK(*sagatScore(g) == Approx(2.0 / 4.0));
  CHECK(*sagatScore(g, SagatQuery::kObstacle) == 1.0);
  CHECK(*sagatScore(g, SagatQuery::kAltitude) == 0.0);
  CHECK_FALSE(sagatScore(g, std::nullopt).value() != 0.5);
  CHECK_FALSE(sagatScore(Sagat{}).has_value());
  Sagat only_traffic = g;
  only_traffic.probes.pop_back();
  CHECK_FALSE(sagatScore(only_traffic, SagatQuery::kAltitude).has_value());
}

TEST_CASE("fly's --sagat and --sagat-queries: the plan, its times seeded, and what is refused", "[unit]") {
  const auto p = parseSagatOptions("10,20.5,30", "obstacle,gate");
  CHECK(p.times_s == std::vector<double>{10, 20.5, 30});
  CHECK(p.queries == std::vector<SagatQuery>{SagatQuery::kObstacle, SagatQuery::kGate});
  CHECK(sagatTimes(p, 1) == p.times_s);
  CHECK(sagatOptions(p) == std::make_pair(std::string("10,20.5,30"), std::string("obstacle,gate")));
  const auto r = parseSagatOptions("random:5:20:80", "");
  const auto t1 = sagatTimes(r, 42), t2 = sagatTimes(r, 42), t3 = sagatTimes(r, 43);
  CHECK(t1 == t2);
  CHECK(t1 != t3);
  REQUIRE(t1.size() == 5);
  CHECK(std::is_sorted(t1.begin(), t1.end()));
  for (const double t : t1) CHECK((t >= 20 && t <= 80));
  // A plan's options read back as the same plan, to the last bit of its times.
  const auto odd = parseSagatOptions("0.1,12.345678901234567", "");
  CHECK(parseSagatOptions(sagatOptions(odd).first, "").times_s == odd.times_s);
  const auto err = [](const std::string& a, const std::string& b) {
    return pav::test::configErrorOf([&] { return parseSagatOptions(a, b); });
  };
  CHECK_THAT(err("10,x", ""), Catch::StartsWith("(command line): --sagat = 10,x: each probe time"));
  CHECK_THAT(err("-1", ""), Catch::StartsWith("(command line): --sagat = -1: each probe time"));
  CHECK_THAT(err("20,10", ""), Catch::Contains("strictly ascending"));
  CHECK_THAT(err("10,,20", ""), Catch::Contains("\"\" is not"));
  CHECK_THAT(err("nan", ""), Catch::Contains("\"nan\" is not"));
  CHECK_THAT(err("random:0:1:2", ""), Catch::Contains("COUNT must be a whole number in [1, 100]"));
  CHECK_THAT(err("random:2.5:1:2", ""), Catch::Contains("COUNT must be"));
  CHECK_THAT(err("random:2:5:1", ""), Catch::Contains("0 <= MIN <= MAX"));
  CHECK_THAT(err("random:2:5", ""), Catch::Contains("must be random:COUNT:MIN:MAX"));
  CHECK_THAT(err("10", "obstacle,wall"), Catch::Contains("\"wall\" is not a query"));
  CHECK_THAT(err("10", "gate,gate"), Catch::Contains("\"gate\" is listed twice"));
  CHECK_THAT(err("", "gate"), Catch::StartsWith("(command line): --sagat-queries = gate: needs --sagat"));
}

TEST_CASE("the session's sagat block: written, added before a tlx block or after it, read back, checked",
          "[unit]") {
  Session s = pav::test::oneFrameSession();
  const Sagat g = twoProbes();
  Tlx t;
  t.ratings = {50, 50, 50, 50, 50, 50};
  for (const char* ext : {".json", ".json.zst"}) {
    const auto first = tmp(std::string("first") + ext), second = tmp(std::string("second") + ext),
               with = tmp(std::string("with") + ext);
    writeSession(s, first.string());
    addSagatToSession(first.string(), g);
    addTlxToSession(first.string(), t);
    writeSession(s, second.string());
    addTlxToSession(second.string(), t);
    addSagatToSession(second.string(), g);  // goes before the tlx block
    Session both = s;
    both.sagat = g;
    both.tlx = t;
    writeSession(both, with.string());
    CHECK(slurp(first) == slurp(with));
    CHECK(slurp(second) == slurp(with));
    CHECK_THROWS_WITH(addSagatToSession(first.string(), g), Catch::Contains("already holds a sagat block"));
    const Session back = readSessionRecords(with.string());
    REQUIRE(back.sagat);
    CHECK(back.sagat->source == "model");
    REQUIRE(back.sagat->probes.size() == 2);
    CHECK(back.sagat->probes[0].tick == 200);
    CHECK(back.sagat->probes[0].items[1].answer.kind == K::kNone);
    CHECK_FALSE(back.sagat->probes[0].items[1].truth.distance_m.has_value());
    CHECK(back.sagat->probes[0].items[0].answer.bearing_deg == 90.0);
    CHECK(sagatJson(*back.sagat) == sagatJson(g));
    REQUIRE(back.tlx);
  }
  // Edited by hand: a verdict or a score that is not the rules', a bearing out of range, a "none" where
  // there is no such answer: the file, field and value named.
  const auto with = tmp("with.json");
  const std::string text = slurp(with);
  const auto edited = [&](const std::string& from, const std::string& to) {
    return pav::test::readErrorOfEdit(text, from, to, tmp("edited.json"));
  };
  const std::string p = tmp("edited.json").string();
  CHECK(
      edited("\"correct\":true", "\"correct\":false") ==
      p + ": sagat.probes[0].items[0].correct = false: is not the verdict of the scoring rules on its truth "
          "and answer");
  CHECK_THAT(edited("\"score\":0.5", "\"score\":0.75"), Catch::StartsWith(p + ": sagat.score = 0.75: "));
  CHECK_THAT(
      edited("\"bearing_deg\":90.0", "\"bearing_deg\":400.0"),
      Catch::StartsWith(p + ": sagat.probes[0].items[0].answer.bearing_deg = 400: must be in [0, 360)"));
  CHECK_THAT(edited("\"kind\":\"unknown\"", "\"kind\":\"none\""),
             Catch::StartsWith(p + ": sagat.probes[0].items[2].answer = none: cannot be \"none\" for gate"));
  CHECK_THAT(edited("\"query\":\"gate\"", "\"query\":\"wall\""),
             Catch::StartsWith(p + ": sagat.probes[0].items[2].query = wall: "));
}

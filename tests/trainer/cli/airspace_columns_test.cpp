// Vertiports (takeoff, landed, hard_landing) and the airspace metrics in analyze's --csv, --json and --long
// on a hand-built flight with known answers: a takeoff from pad A, the corridor's route with a
// gate skipped and a geofence cut, a loss of separation, a landing on pad B. A session without an airspace
// gets empty cells and nulls, not zeros.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/session/session.hpp"
#include "support/corridor.hpp"
#include "support/csv_rows.hpp"
#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using pav::recordings::Frame;
using pav::recordings::Scenario;

fs::path dir() {
  return pav::test::processFolder("pav_airspace_columns_test");
}

using pav::test::slurp;

int run(const std::string& args) {
  return pav::test::runCli(dir(), args).status;
}

// The corridor of tests/support/corridor.hpp (an east-west airway, two gates, a
// geofence north of it), two pads, one traffic PAV (its metrics come from the frames' traffic.* fields).
Scenario corridor() {
  Scenario sc = pav::test::corridorScenario();
  sc.obstacles.clear();
  sc.airspace.vertiports = {{"A", Eigen::Vector3d(0, 0, 0), Eigen::Vector2d(10, 10), 0.0},
                            {"B", Eigen::Vector3d(200, 30, 0), Eigen::Vector2d(8, 6), 90.0}};
  sc.airspace.origin = "A";
  sc.airspace.destination = "B";
  pav::recordings::TrafficPavSpec pav;
  pav.route = {{Eigen::Vector3d(0, 100, 25), 5.0}, {Eigen::Vector3d(200, 100, 25), 5.0}};
  sc.traffic.pavs.push_back(pav);
  return sc;
}

// Appends a straight leg from the last frame's position to b at speed (frames at 100 Hz), or `hold` frames
// standing still.
void leg(std::vector<Frame>& fs, const Eigen::Vector3d& b, double speed) {
  const Eigen::Vector3d a = fs.back().p_WB;
  const int n = static_cast<int>(std::lround((b - a).norm() / speed * 100.0));
  for (int k = 1; k <= n; ++k) {
    Frame f;
    f.tick = fs.back().tick + 10;
    f.t_s = static_cast<double>(f.tick) / 1000.0;
    f.p_WB = a + (b - a) * (static_cast<double>(k) / n);
    f.v_WB_W = (b - a).normalized() * speed;
    fs.push_back(f);
  }
}
void hold(std::vector<Frame>& fs, int n) {
  for (int k = 0; k < n; ++k) {
    Frame f = fs.back();
    f.tick += 10;
    f.t_s = static_cast<double>(f.tick) / 1000.0;
    f.v_WB_W.setZero();
    fs.push_back(f);
  }
}

// 1 s at rest on pad A, up at 2 m/s, the corridor's route (gate 2 skipped, the fence cut), over pad B, down
// at 0.8 m/s to 0.2 m at (201, 30.5), 2 s at rest there.
std::vector<Frame> flight() {
  std::vector<Frame> fs(1);
  fs[0].p_WB = Eigen::Vector3d(0, 0, 0.2);
  hold(fs, 100);
  leg(fs, {0, 0, 25}, 2.0);
  leg(fs, {90, 0, 25}, 10.0);
  leg(fs, {110, 30, 25}, 10.0);
  leg(fs, {201, 30.5, 25}, 10.0);
  leg(fs, {201, 30.5, 0.2}, 0.8);
  hold(fs, 200);
  return fs;
}

using pav::test::csvRows;

}  // namespace

TEST_CASE("vertiports: a takeoff from the pad it rests on, a landing at rest within the touchdown limit",
          "[unit]") {
  const Scenario sc = corridor();
  const auto fs = flight();
  pav::recordings::PadTracker pads(sc.airspace, 0.01);
  std::vector<std::pair<std::string, pav::recordings::PadEvent>> seen;
  for (const auto& f : fs) {
    if (auto e = pads.update(f.p_WB, f.v_WB_W)) seen.emplace_back(e->type, *e);
  }
  REQUIRE(seen.size() == 2);
  CHECK(seen[0].first == "takeoff");
  CHECK(seen[0].second.pad == 0);
  CHECK(seen[1].first == "landed");
  CHECK(seen[1].second.pad == 1);
  CHECK(seen[1].second.touchdown_mps == Approx(0.8));
  CHECK(seen[1].second.offset_m == Approx(std::hypot(1.0, 0.5)));
  CHECK(pads.restingPad() == 1);

  // The same descent at 2 m/s is a hard landing (limit 1 m/s); beside the pad, no landing at all.
  for (const double x : {201.0, 206.0}) {
    std::vector<Frame> h(1);
    h[0].p_WB = Eigen::Vector3d(x, 30.5, 20);
    leg(h, {x, 30.5, 0.2}, 2.0);
    hold(h, 150);
    pav::recordings::PadTracker t(sc.airspace, 0.01);
    std::vector<std::string> types;
    for (const auto& f : h)
      if (auto e = t.update(f.p_WB, f.v_WB_W)) types.push_back(e->type);
    INFO("x = " << x);
    CHECK(types == (x == 201.0 ? std::vector<std::string>{"hard_landing"} : std::vector<std::string>{}));
  }
}

TEST_CASE("analyze --csv, --json, --long carry the airspace and vertiport metrics, none without an airspace",
          "[functional]") {
  const Scenario sc = corridor();
  pav::recordings::Session s;
  s.scenario = sc;
  s.frames = flight();
  // The loss of separation: 10 m (intrusion 0.4) over frames [500, 650); 100 m otherwise.
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const bool los = k >= 500 && k < 650;
    s.frames[k].extra = {{"traffic.separation", los ? 10.0 : 100.0}, {"traffic.intrusion", los ? 0.4 : 0.0}};
  }
  s.events = {{s.frames[400].tick, s.frames[400].t_s, "conflict", "predicted"},
              {s.frames[700].tick, s.frames[700].t_s, "conflict", "predicted"},
              {s.frames[2000].tick, s.frames[2000].t_s, "airway_exit", "out"}};
  s.summary = pav::recordings::summarize(s.scenario, s.frames, s.events, "completed");
  const std::string with = (dir() / "with.json").string(), without = (dir() / "without.json").string();
  pav::recordings::writeSession(s, with);
  pav::recordings::Session plain;
  plain.frames = std::vector<Frame>(s.frames.begin(), s.frames.begin() + 100);
  plain.summary = pav::recordings::summarize(plain.scenario, plain.frames, {}, "completed");
  pav::recordings::writeSession(plain, without);

  const std::string csv = (dir() / "a.csv").string(), js = (dir() / "a.json").string(),
                    tidy = (dir() / "a-long.csv").string();
  for (const auto& p : {csv, js, tidy}) fs::remove(p);
  REQUIRE(run("analyze " + with + " " + without + " --csv " + csv + " --json " + js + " --long " + tidy) ==
          0);

  // Known answers of the flight (the route: start (0, 0, 0.2) -> gate 1 -> gate 2).
  const double ideal = (Eigen::Vector3d(50, 0, 25) - Eigen::Vector3d(0, 0, 0.2)).norm() + 100.0;
  const double takeoff_t = 1.0 + 0.31 / 2.0;  // the first frame above 0.5 m: z = 0.2 + 2 m/s * 0.155 s
  const std::map<std::string, double> expected = {
      {"gates", 2},
      {"gates_passed", 1},
      {"gates_missed", 1},
      {"gates_in_order", 1},
      {"geofence_violations", 1},
      {"geofence_max_depth", 14.0},
      {"airway_exits", 1},
      {"los_count", 1},
      {"los_time", 1.5},
      {"traffic_min_separation", 10.0},
      {"los_max_intrusion", 0.4},
      {"conflicts", 2},
      {"route_ideal", ideal},
      {"route_ideal_time", ideal / 10.0},
      {"landed_on_destination", 1},
      {"touchdown_speed", 0.8},
      {"landing_offset", std::hypot(1.0, 0.5)},
      {"takeoff_time", takeoff_t},
      {"landings", 1},
      {"hard_landings", 0},
  };
  const std::vector<std::string> undefined_here = {"route_flown", "route_efficiency", "route_time"};

  // The wide CSV: a column per metric, the session's row with the values, the plain one's cells empty.
  const auto rows = csvRows(slurp(csv));
  REQUIRE(rows.size() == 3);
  const auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < rows[0].size(); ++k)
      if (rows[0][k] == name) return k;
    FAIL("no column " << name);
    return std::size_t{0};
  };
  for (const auto& [name, value] : expected) {
    INFO(name);
    const std::size_t k = column(name);
    REQUIRE(rows[1].size() == rows[0].size());
    REQUIRE_FALSE(rows[1][k].empty());
    CHECK(std::stod(rows[1][k]) == Approx(value).margin(0.051));
    CHECK(rows[2][k].empty());
  }
  for (const auto& name : undefined_here) CHECK(rows[1][column(name)].empty());
  CHECK(std::stod(rows[1][column("airway_deviation_max")]) > 25.0);
  CHECK(rows[2][column("airway_deviation_max")].empty());

  // The JSON: the same numbers, null for the plain session; units for every column.
  const auto j = nlohmann::json::parse(slurp(js));
  for (const auto& [name, value] : expected) {
    INFO(name);
    REQUIRE(j["sessions"][0]["metrics"][name].is_number());
    CHECK(j["sessions"][0]["metrics"][name].get<double>() == Approx(value).margin(0.051));
    CHECK(j["sessions"][1]["metrics"][name].is_null());
    CHECK(j["units"].contains(name));
  }
  CHECK(j["units"]["touchdown_speed"] == "m/s");

  // The long CSV: one row per session and metric with the value and unit (after the nine factor columns).
  std::map<std::pair<std::string, std::string>, std::string> values;
  for (const auto& r : csvRows(slurp(tidy))) {
    if (r.size() == 12) values[{r[0], r[9]}] = r[10];
  }
  for (const auto& [name, value] : expected) {
    INFO(name);
    REQUIRE(values.count({with, name}));
    CHECK(std::stod(values[{with, name}]) == Approx(value).margin(0.051));
    CHECK(values[{without, name}].empty());
  }
}

// Traffic routes with fly-by and fly-over turns (recordings/scenario/traffic_path.hpp): the arc's geometry,
// the waypoint passed or not, position and velocity continuous, the velocity the derivative of the position,
// the boxes bounding the positions, and the turns that cannot be flown refused naming the field.
#include "recordings/scenario/traffic_path.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/scenario.hpp"

namespace {

using pav::recordings::PathSample;
using pav::recordings::RoutePoint;
using pav::recordings::TrafficPath;
using pav::recordings::TrafficPavSpec;
using pav::recordings::Turn;

constexpr double kG = 9.80665;

TrafficPavSpec corner(Turn turn, double speed = 8.0) {
  TrafficPavSpec p;
  p.spawn_t_s = 2.0;
  p.route = {{Eigen::Vector3d(0, 0, 20), speed, Turn::kSharp},
             {Eigen::Vector3d(100, 0, 20), speed, turn},
             {Eigen::Vector3d(100, 100, 20), speed, Turn::kSharp}};
  return p;
}

// Samples every dt over the whole path.
std::vector<PathSample> samples(const TrafficPath& path, double dt) {
  std::vector<PathSample> out;
  for (double t = path.t_begin_s; t < path.t_end_s; t += dt) out.push_back(pav::recordings::pathAt(path, t));
  return out;
}

// Position and velocity continuous: between samples dt apart the position moves at most the path's top speed
// times dt, and the velocity changes at most by a bounded acceleration times dt (a sharp corner jumps by v).
void requireContinuous(const std::vector<PathSample>& s, double dt, double max_speed, double max_accel) {
  for (std::size_t i = 1; i < s.size(); ++i) {
    INFO("sample " << i);
    REQUIRE((s[i].p_W - s[i - 1].p_W).norm() <= max_speed * dt * (1 + 1e-9) + 1e-12);
    REQUIRE((s[i].v_W - s[i - 1].v_W).norm() <= max_accel * dt);
  }
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pav_traffic_path_test_" + name + ".json");
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST_CASE("the turn radius is the larger of the bank limit's and the turn-rate limit's", "[unit]") {
  // 8 m/s: v^2 / (g tan 30 deg) = 11.30 m; v / 45 deg/s = 10.19 m.
  CHECK(pav::recordings::turnRadius(8.0, 30.0, 45.0, kG) == Approx(64.0 / (kG * std::tan(M_PI / 6))));
  // 3 m/s: the rate limit, 3 / (pi / 4) = 3.82 m, beats the bank's 1.59 m.
  CHECK(pav::recordings::turnRadius(3.0, 30.0, 45.0, kG) == Approx(3.0 / (M_PI / 4)));
}

TEST_CASE("a fly-by turn flies the arc tangent to both legs and never reaches the waypoint", "[unit]") {
  const auto pav = corner(Turn::kFlyBy);
  const auto path = pav::recordings::trafficPath(pav, "traffic.pavs[0]");
  const double r = pav::recordings::turnRadius(8.0, 30.0, 45.0, kG);
  // A 90 deg left turn at (100, 0): tangent points 100 - r along each leg, the centre at (100 - r, r).
  const Eigen::Vector2d centre(100.0 - r, r), waypoint(100.0, 0.0);
  const auto s = samples(path, 1e-3);
  double nearest = 1e9;
  std::size_t on_arc = 0;
  for (const auto& q : s) {
    const Eigen::Vector2d p = q.p_W.head<2>();
    REQUIRE(q.p_W.z() == Approx(20.0).margin(1e-9));
    REQUIRE(q.v_W.norm() == Approx(8.0).margin(1e-9));  // one speed on the legs and through the turn
    REQUIRE(p.x() <= 100.0 + 1e-9);                     // never past the corner on the first leg's line
    REQUIRE(p.y() >= -1e-9);
    nearest = std::min(nearest, (p - waypoint).norm());
    if (p.x() > 100.0 - r + 1e-9 && p.y() < r - 1e-9) {  // inside the turn's square: on the arc
      ++on_arc;
      REQUIRE((p - centre).norm() == Approx(r).margin(1e-6));
    }
  }
  CHECK(on_arc > 100);
  // The arc's midpoint is the closest approach: r / cos(45 deg) - r from the waypoint.
  CHECK(nearest == Approx(r * (std::sqrt(2.0) - 1.0)).margin(1e-4));
  CHECK(nearest > 1.0);
  requireContinuous(s, 1e-3, 8.0, 1.01 * 64.0 / r);  // the centripetal v^2 / r
  // The turn is shorter than the corner: it arrives earlier than the legs' 200 m at 8 m/s.
  CHECK(path.t_end_s - path.t_begin_s == Approx((200.0 - 2 * r + 0.5 * M_PI * r) / 8.0));
}

TEST_CASE("a fly-over turn passes over the waypoint, then turns back onto the next leg", "[unit]") {
  for (const double deg : {30.0, 90.0, 150.0, 180.0}) {
    INFO(deg << " deg");
    TrafficPavSpec pav = corner(Turn::kFlyOver);
    const double a = deg * M_PI / 180.0;
    pav.route[2].p_W = Eigen::Vector3d(100.0 + 150.0 * std::cos(a), 150.0 * std::sin(a), 20.0);
    const auto path = pav::recordings::trafficPath(pav, "traffic.pavs[0]");
    const double r = pav::recordings::turnRadius(8.0, 30.0, 45.0, kG);
    const auto s = samples(path, 1e-3);
    const Eigen::Vector2d waypoint(100.0, 0.0), leg(std::cos(a), std::sin(a));
    double nearest = 1e9, beyond = -1e9;
    for (const auto& q : s) {
      nearest = std::min(nearest, (q.p_W.head<2>() - waypoint).norm());
      beyond = std::max(beyond, q.p_W.x());
    }
    CHECK(nearest < 8.0 * 1e-3);      // within one sample's travel of the waypoint
    CHECK(beyond > 100.0 + 0.1 * r);  // it overshoots the corner
    requireContinuous(s, 1e-3, 8.0, 1.01 * 64.0 / r);
    // The last stretch is on the next leg, flown along it.
    const auto end = pav::recordings::pathAt(path, path.t_end_s - 1.0);
    const Eigen::Vector2d off = end.p_W.head<2>() - waypoint;
    CHECK(std::abs(off.x() * leg.y() - off.y() * leg.x()) < 1e-6);
    CHECK((end.v_W.head<2>() - 8.0 * leg).norm() < 1e-6);
  }
}

TEST_CASE("through climbs and speed changes the velocity is the derivative of the position, continuous",
          "[unit]") {
  TrafficPavSpec pav;
  pav.spawn_t_s = -3.0;
  pav.route = {{Eigen::Vector3d(0, 0, 20), 6.0, Turn::kSharp},
               {Eigen::Vector3d(120, 10, 26), 6.0, Turn::kFlyBy},
               {Eigen::Vector3d(150, 130, 32), 10.0, Turn::kFlyOver},
               {Eigen::Vector3d(20, 200, 26), 7.0, Turn::kFlyBy},
               {Eigen::Vector3d(-100, 120, 26), 9.0, Turn::kSharp}};
  const auto path = pav::recordings::trafficPath(pav, "traffic.pavs[0]");
  REQUIRE(path.pieces.size() >= 8);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> at(path.t_begin_s + 1e-3, path.t_end_s - 1e-3);
  const double h = 1e-5;
  for (int i = 0; i < 2000; ++i) {
    const double t = at(rng);
    const auto p = pav::recordings::pathAt(path, t);
    const Eigen::Vector3d fd =
        (pav::recordings::pathAt(path, t + h).p_W - pav::recordings::pathAt(path, t - h).p_W) / (2 * h);
    INFO("t = " << t);
    REQUIRE((fd - p.v_W).norm() < 1e-4);
    REQUIRE(p.v_W.norm() <= path.max_speed_mps * (1 + 1e-12));
  }
  // Continuous everywhere (the accelerations of the arcs are a few m/s^2).
  requireContinuous(samples(path, 1e-3), 1e-3, path.max_speed_mps, 20.0);
  // The positions of any stretch lie in its box.
  std::uniform_real_distribution<double> len(0.0, 5.0);
  for (int i = 0; i < 300; ++i) {
    const double a = at(rng), z = a + len(rng);
    Eigen::Vector3d lo, hi;
    pav::recordings::pathBox(path, a, z, lo, hi);
    for (double t = a; t <= z; t += 0.01) {
      const Eigen::Vector3d p = pav::recordings::pathAt(path, std::min(t, path.t_end_s)).p_W;
      REQUIRE((p.array() >= lo.array() - 1e-9).all());
      REQUIRE((p.array() <= hi.array() + 1e-9).all());
    }
  }
}

TEST_CASE("turns that cannot be flown are refused naming the point and the rule", "[functional]") {
  const auto load = [](const std::string& name, const std::string& route, const std::string& extra = "") {
    return pav::recordings::loadScenario(
        writeTemp(name, R"({"traffic": {"pavs": [{"id": 900, "route": )" + route + "}]" + extra + "}}"));
  };
  // Reading: the object form and the PAV's default turn; the header keeps them.
  const auto sc =
      load("ok",
           R"([[0, 0, 30, 8], {"at": [100, 0, 30], "speed": 8, "turn": "fly-over"}, [100, 100, 30, 8],
                           [0, 100, 30, 8]], "turn": "fly-by", "max_bank": 25, "max_turn_rate": 30)");
  const auto& r = sc.traffic.pavs[0].route;
  CHECK(r[1].turn == Turn::kFlyOver);
  CHECK(r[2].turn == Turn::kFlyBy);
  CHECK(sc.traffic.pavs[0].max_bank_deg == 25.0);
  const auto again = writeTemp("again", pav::recordings::scenarioJson(sc));
  CHECK(pav::recordings::scenarioJson(pav::recordings::loadScenario(again)) ==
        pav::recordings::scenarioJson(sc));
  // A fly-by cannot reverse; legs too short for the radius; an unknown turn; a vertical leg.
  CHECK_THROWS_WITH(
      load("reverse", R"([[0, 0, 30, 8], [100, 0, 30, 8], [0, 0.001, 30, 8]], "turn": "fly-by")"),
      Catch::Contains("traffic.pavs[0].route[1].turn = \"fly-by\"") && Catch::Contains("cannot reverse"));
  CHECK_THROWS_WITH(load("short", R"([[0, 0, 30, 8], [100, 0, 30, 8], [100, 5, 30, 8]], "turn": "fly-by")"),
                    Catch::Contains("traffic.pavs[0].route[1].turn") && Catch::Contains("too short"));
  CHECK_THROWS_WITH(load("name", R"([[0, 0, 30, 8], {"at": [100, 0, 30], "speed": 8, "turn": "loop"}])"),
                    Catch::Contains("traffic.pavs[0].route[1].turn = \"loop\""));
  CHECK_THROWS_WITH(
      load("vertical", R"([[0, 0, 30, 8], [0, 0, 60, 8], [100, 0, 60, 8]], "turn": "fly-over")"),
      Catch::Contains("traffic.pavs[0].route[1].turn") && Catch::Contains("vertical"));
  CHECK_THROWS_AS(load("bank", R"([[0, 0, 30, 8], [100, 0, 30, 8]], "max_bank": 89)"),
                  pav::recordings::ConfigError);
}

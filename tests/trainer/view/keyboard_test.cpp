// The keyboard pilot's sticks (input/keyboard_pilot.hpp): rates and centring, and the assisted flight modes
// (input/flight_mode.hpp) flown on the bare vehicle, without SDL.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "input/flight_mode.hpp"
#include "input/fly.hpp"
#include "input/keyboard_pilot.hpp"
#include "input/stick.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/video.hpp"

using namespace pav;

TEST_CASE("keyboard sticks move at their rate while held and spring back to centre", "[unit]") {
  input::KeyboardConfig c;
  c.rate_per_s = 2.0;
  c.centre_per_s = 4.0;
  std::array<double, 4> s{0, 0, 0, 0};
  s = input::keyboardSticks(s, {1, -1, 0, 0}, 0.25, c);
  CHECK(s[0] == Approx(0.5));
  CHECK(s[1] == Approx(-0.5));
  CHECK(s[2] == 0.0);
  s = input::keyboardSticks(s, {1, -1, 0, 0}, 1.0, c);  // held on: the stop, no further
  CHECK(s[0] == 1.0);
  CHECK(s[1] == -1.0);
  s = input::keyboardSticks(s, {0, 0, 0, 0}, 0.125, c);  // released: back toward centre at 4/s
  CHECK(s[0] == Approx(0.5));
  CHECK(s[1] == Approx(-0.5));
  s = input::keyboardSticks(s, {0, 0, 0, 0}, 1.0, c);  // and stops there, no overshoot
  CHECK(s[0] == 0.0);
  CHECK(s[1] == 0.0);
}

namespace {

// The keyboard pilot without SDL: which keys are held is a function of time (a scripted tapper), the sticks
// move as the keys move them, the flight mode makes the command.
class Tapper final : public input::Pilot {
 public:
  Tapper(input::FlightMode mode, std::function<std::array<int, 4>(double)> held)
      : mode_(mode), held_(std::move(held)) {}
  input::PilotSample sample(std::int64_t, double t, const vehicle::VehicleState& state) override {
    sticks_ = input::keyboardSticks(sticks_, held_(t), started_ ? t - last_t_ : 0.0, config_);
    started_ = true;
    last_t_ = t;
    const vehicle::VehicleModel model;
    const auto shaped = input::shapeAxes(sticks_, config_.shaping);
    const double hover = model.mass_kg * model.gravity_mps2;
    input::PilotSample out;
    out.raw = sticks_;
    out.command = input::flightModeCommand(mode_, shaped,
                                           input::stickCommand(shaped, config_.shaping, model.limits, hover),
                                           state, config_.mode_params, model, memory_);
    return out;
  }
  input::PilotInfo info() const override { return {"test", "", "", ""}; }

 private:
  input::FlightMode mode_;
  std::function<std::array<int, 4>(double)> held_;
  input::KeyboardConfig config_;
  input::FlightModeState memory_;
  std::array<double, 4> sticks_{0, 0, 0, 0};
  double last_t_ = 0.0;
  bool started_ = false;
};

// A 0.12 s tap on W (throttle up) at t = 1 s.
std::array<int, 4> wTap(double t) {
  return {0, 0, 0, t >= 1.0 && t < 1.12 ? 1 : 0};
}

}  // namespace

TEST_CASE("altitude mode: a throttle tap leaves no lasting climb, manual keeps climbing", "[functional]") {
  Tapper manual(input::FlightMode::kManual, wTap), hold(input::FlightMode::kAltitude, wTap);
  const auto m = test::fly(manual, 12.0);
  const auto a = test::fly(hold, 12.0);
  const double z0 = 1.5;
  // Manual (the raw keyboard before): the tap's extra thrust is never taken back, the vehicle climbs on.
  CHECK(m.state.back().p_WB.z() > z0 + 1.5);
  CHECK(m.state.back().v_WB_W.z() > 0.1);
  // Altitude hold: a few centimetres up, then held still.
  CHECK(std::abs(a.state.back().p_WB.z() - z0) < 0.3);
  CHECK(std::abs(a.state.back().v_WB_W.z()) < 0.02);
  double zmax = 0;
  for (const auto& s : a.state) zmax = std::max(zmax, s.p_WB.z());
  CHECK(zmax < z0 + 0.3);
}

TEST_CASE("altitude mode: a held throttle key climbs at the commanded rate, and the release holds there",
          "[functional]") {
  // W held from 1 s to 4 s: the stick at the stop, 1.5 m/s up; then held at the new altitude.
  Tapper hold(input::FlightMode::kAltitude, [](double t) {
    return std::array<int, 4>{0, 0, 0, t >= 1.0 && t < 4.0 ? 1 : 0};
  });
  const auto a = test::fly(hold, 10.0);
  const auto at = [&](double t) { return static_cast<std::size_t>(std::lround(t * 200)); };
  CHECK(a.state[at(3.5)].v_WB_W.z() == Approx(1.5).margin(0.1));
  const double z_end = a.state.back().p_WB.z();
  CHECK(z_end > 1.5 + 3.5);
  CHECK(std::abs(a.state[at(7.0)].p_WB.z() - z_end) < 0.05);  // holding since
  CHECK(std::abs(a.state.back().v_WB_W.z()) < 0.02);
  // An upward push it did not command (the assist's lift, a gust): taken back to the held altitude.
  Tapper pushed(input::FlightMode::kAltitude, [](double) { return std::array<int, 4>{0, 0, 0, 0}; });
  const auto p = test::fly(pushed, 8.0, {}, Eigen::Vector3d(0, 0, 3.0), Eigen::Vector3d(0, 0, 1.5));
  CHECK(std::abs(p.state.back().p_WB.z() - p.state[at(1.0)].p_WB.z()) < 0.6);
  CHECK(std::abs(p.state.back().v_WB_W.z()) < 0.05);
}

TEST_CASE("position mode: a released pitch key brakes to a stop, altitude held meanwhile", "[functional]") {
  // Up arrow held 1 s to 4 s: forward at up to 4 m/s, then released: the vehicle stops and stays.
  Tapper pos(input::FlightMode::kPosition, [](double t) {
    return std::array<int, 4>{0, t >= 1.0 && t < 4.0 ? 1 : 0, 0, 0};
  });
  Tapper alt(input::FlightMode::kAltitude, [](double t) {
    return std::array<int, 4>{0, t >= 1.0 && t < 4.0 ? 1 : 0, 0, 0};
  });
  const auto p = test::fly(pos, 12.0);
  const auto a = test::fly(alt, 12.0);
  const auto at = [&](double t) { return static_cast<std::size_t>(std::lround(t * 200)); };
  CHECK(p.state[at(4.0)].v_WB_W.x() > 2.0);
  CHECK(p.state[at(4.0)].v_WB_W.x() < 4.3);
  CHECK(std::abs(p.state.back().v_WB_W.x()) < 0.05);
  CHECK(std::abs(p.state.back().p_WB.z() - 1.5) < 0.3);
  // In altitude mode the released stick is level attitude: the vehicle coasts on (drag slows it only).
  CHECK(a.state.back().v_WB_W.x() > 0.5);
  CHECK(std::abs(a.state.back().p_WB.z() - 1.5) < 0.3);
}

TEST_CASE("flight modes by name, and their cycle", "[unit]") {
  input::FlightMode m{};
  CHECK(input::flightModeFromName("altitude", m));
  CHECK(m == input::FlightMode::kAltitude);
  CHECK(input::flightModeFromName("raw", m));
  CHECK(m == input::FlightMode::kManual);
  CHECK(input::flightModeFromName("position", m));
  CHECK(m == input::FlightMode::kPosition);
  CHECK_FALSE(input::flightModeFromName("sport", m));
  CHECK(input::nextFlightMode(input::FlightMode::kManual) == input::FlightMode::kAltitude);
  CHECK(input::nextFlightMode(input::FlightMode::kPosition) == input::FlightMode::kManual);
  CHECK(std::string(input::flightModeName(input::KeyboardConfig{}.mode)) == "altitude");
}

TEST_CASE("view modes cycle chase, first person, top-down, and bad view and video options are refused",
          "[unit]") {
  using trainer::ViewMode;
  CHECK(trainer::nextView(ViewMode::kChase) == ViewMode::kFirstPerson);
  CHECK(trainer::nextView(ViewMode::kFirstPerson) == ViewMode::kTopDown);
  CHECK(trainer::nextView(ViewMode::kTopDown) == ViewMode::kChase);
  CHECK(trainer::parseVideoSize("1280x720") == std::pair<int, int>{1280, 720});
  CHECK_THROWS_AS(trainer::parseVideoSize("1279x720"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("x720"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("20x20"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("-640x480"), recordings::ConfigError);
  CHECK(trainer::parseScreenshotAt("2.5:a.png") == std::pair<double, std::string>{2.5, "a.png"});
  CHECK_THROWS_AS(trainer::parseScreenshotAt("a.png"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseScreenshotAt("-1:a.png"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseScreenshotAt("1:a.jpg"), recordings::ConfigError);
}

TEST_CASE("the HUD counts a gate missed and then flown through once", "[unit]") {
  recordings::Scenario sc;
  trainer::HudTracker t(sc);
  recordings::Event e;
  e.type = recordings::events::kGateMissed;
  e.detail = "gate 1: crossed outside it, 0.20 m right and -2.34 m above its centre";
  t.event(e);
  CHECK(t.state().next_gate == 2);
  e.type = recordings::events::kGate;
  e.detail = "gate 1 passed in order, 0.10 m right and 0.00 m above its centre";
  t.event(e);
  CHECK(t.state().next_gate == 2);
  e.detail = "gate 2 passed in order, 0.10 m right and 0.00 m above its centre";
  t.event(e);
  CHECK(t.state().next_gate == 3);
}

TEST_CASE("the results screen: the verdict with points as recorded, every criterion and reason", "[unit]") {
  CHECK(trainer::pointsText(139.5) == "139.5");
  CHECK(trainer::pointsText(140.0) == "140");
  CHECK(trainer::pointsText(0.0) == "0");
  recordings::Session s;
  s.scenario.name = "lesson-obstacle";
  recordings::LessonResult l;
  l.name = "obstacle-with-assist";
  l.passed = false;
  l.score = 39.5;
  l.max_score = 140;
  l.criteria = {{"gates", true, 10, 10, "1 of 1 passed"}, {"clearance", false, 0, 20, "min 0.00 m"}};
  l.penalties = {{"1 collision", 50}};
  l.reasons = {"clearance: min 0.00 m under 0.50 m", "time limit: last gate at 29.10 s, limit 28 s"};
  s.summary.lesson = l;
  s.summary.outcome = "CRASH";
  s.summary.collisions = 1;
  s.summary.debrief.flight_time_s = 30;
  const auto r = trainer::resultsScreen(s);
  CHECK(r.title == "Lesson obstacle-with-assist");
  CHECK(r.verdict == "FAILED  39.5/140 points");
  CHECK_FALSE(r.good);
  std::string all;
  for (const auto& line : r.lines) all += line.text + "\n";
  INFO(all);
  CHECK(all.find("ok    gates  10/10  1 of 1 passed") != std::string::npos);
  CHECK(all.find("FAIL  clearance  0/20  min 0.00 m") != std::string::npos);
  CHECK(all.find("penalty  -50  1 collision") != std::string::npos);
  CHECK(all.find("why failed: clearance") != std::string::npos);
  CHECK(all.find("why failed: time limit") != std::string::npos);  // every reason, not the first alone
  CHECK(all.find("1 obstacle contact, 0 ground contacts") != std::string::npos);
  CHECK(all.find("flight time 30.0 s") != std::string::npos);
  // Without a lesson: the outcome is the verdict.
  recordings::Session plain;
  plain.scenario.name = "paper-headon";
  CHECK(trainer::resultsScreen(plain).verdict == "SAFE: no contact");
  // SAGAT probes: how many answers were right, query by query (the trainee sees what they lost track of).
  recordings::Sagat g;
  recordings::SagatProbe p;
  recordings::SagatItem right, wrong;
  right.query = recordings::SagatQuery::kGate;
  right.truth.distance_m = 30;
  right.answer = {recordings::SagatAnswer::Kind::kValue, 30, 0};
  wrong.query = recordings::SagatQuery::kObstacle;
  wrong.truth = {10.0, 90.0};  // answered "don't know"
  p.items = {wrong, right};
  g.probes = {p, p};
  plain.sagat = g;
  const auto lines = trainer::resultsScreen(plain).lines;
  CHECK(lines.back().text == "awareness (SAGAT)  2 of 4 answers right in 2 probes: obstacle 0/2, gate 2/2");
}

TEST_CASE("stuck: a safe session that stalled where its approach slowed, for 10 s or more", "[unit]") {
  recordings::Summary m;
  m.duration_s = 40;
  CHECK_FALSE(trainer::stuckFor(m));  // no approach
  recordings::StopPoint stop;
  stop.t_s = 25.82;
  stop.p_WB = Eigen::Vector3d(10.85, 0, 4.9);
  m.stop = stop;
  m.final_position_W = Eigen::Vector3d(10.83, 0.0, 4.87);  // the u-trap: still there at the end
  REQUIRE(trainer::stuckFor(m));
  CHECK(*trainer::stuckFor(m) == Approx(14.18));
  m.final_position_W = Eigen::Vector3d(38.6, 0, 1.3);  // the head-on: flew on over the cube
  CHECK_FALSE(trainer::stuckFor(m));
  m.final_position_W = stop.p_WB;
  m.duration_s = 30;  // stalled only 4 s before the end
  CHECK_FALSE(trainer::stuckFor(m));
  m.duration_s = 40;
  m.outcome = recordings::kOutcomeContact;  // contacts are said as contacts
  CHECK_FALSE(trainer::stuckFor(m));
  recordings::Session s;
  s.summary = m;
  s.summary.outcome = recordings::kOutcomeSafe;
  CHECK(trainer::resultsScreen(s).verdict.rfind("STUCK", 0) == 0);
  CHECK_FALSE(trainer::resultsScreen(s).good);
}

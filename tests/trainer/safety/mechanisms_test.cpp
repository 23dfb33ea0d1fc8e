// The two ways the paper's field lets a careless pilot hit, as regression tests: the paper's mode
// reproduces the contact for the stated reason, the improved mode keeps clearance.
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "avoidance/field.hpp"
#include "input/cruise_pilot.hpp"
#include "input/guidance.hpp"
#include "recordings/json/pilot_script.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"
#include "vehicle/vehicle.hpp"

namespace {

using namespace pav;

constexpr double kDeg = M_PI / 180.0;

safety::Encounter handMade(const Eigen::Vector3d& start, const Eigen::Vector3d& target, double speed,
                           const recordings::ObstacleSpec& obstacle, double duration_s) {
  safety::Encounter e;
  e.scenario.name = "mechanism";
  e.scenario.sensor.type = recordings::SensorSpec::Type::kPoints;
  e.scenario.obstacles = {obstacle};
  e.scenario.initial_position_W = start;
  Eigen::Vector3d dir = target - start;
  dir.z() = 0.0;
  e.scenario.initial_velocity_W = speed * dir.normalized();
  e.scenario.duration_s = duration_s;
  e.pilot = recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless;
  e.pilot.target_W = target;
  e.pilot.speed_mps = speed;
  e.speed_mps = speed;
  e.nominal_s = (target - start).norm() / speed;
  return e;
}

recordings::ObstacleSpec block(const Eigen::Vector3d& center, const Eigen::Vector3d& size) {
  recordings::ObstacleSpec o;
  o.center_W = center;
  o.size_m = size;
  o.sampling = recordings::ObstacleSpec::Sampling::kSurface;
  o.n_points =
      static_cast<int>(21.0 * 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z()));
  return o;
}

const recordings::Frame* frameAt(const recordings::Session& s, std::int64_t tick) {
  const recordings::Frame* best = nullptr;
  for (const auto& f : s.frames)
    if (f.tick <= tick) best = &f;
  return best;
}

std::int64_t firstCollision(const recordings::Session& s) {
  for (const auto& e : s.events)
    if (e.type == recordings::events::kCollision) return e.tick;
  return -1;
}

// The frustum of eq 4 (98 x 72.56 deg about +x_B) by bearings, computed here with atan2: the oracle.
bool inFrustum(const Eigen::Vector3d& p_B) {
  return p_B.x() > 0 && std::abs(std::atan2(p_B.y(), p_B.x())) <= 49.0 * kDeg &&
         std::abs(std::atan2(p_B.z(), p_B.x())) <= 36.28 * kDeg;
}

safety::Condition paper() {
  return safety::conditions("paper", false)[1];
}
safety::Condition improved() {
  return safety::conditions("improved", false)[1];
}

// A pilot who flies over a block at 3 m, stops just short of its far edge and steers back down to 1 m: the
// block was in view on the way in and is straight below now, out of the camera's vertical FOV.
class DescendingPilot final : public input::Pilot {
 public:
  DescendingPilot(double x_stop, const vehicle::VehicleModel& m) : x_stop_(x_stop), model_(m) {}
  input::PilotSample sample(std::int64_t, double, const vehicle::VehicleState& s) override {
    descending_ = descending_ || s.p_WB.x() >= x_stop_;
    const Eigen::Vector3d v_ref = descending_ ? Eigen::Vector3d(0.8 * (x_stop_ - s.p_WB.x()), 0.0, -0.8)
                                              : Eigen::Vector3d(2.0, 0.0, 1.0 * (3.0 - s.p_WB.z()));
    input::VelocityLoop loop;
    input::PilotSample out;
    out.command = input::velocityCommand(model_, s, v_ref, 0.0, loop);
    out.raw = input::normalised(out.command, model_.limits);
    return out;
  }
  input::PilotInfo info() const override { return {"test-descending", "", "", ""}; }

 private:
  double x_stop_;
  vehicle::VehicleModel model_;
  bool descending_ = false;
};

safety::Condition improvedWithout(avoidance::Switch avoidance::ImprovedParams::*change) {
  safety::Condition c = improved();
  (c.improved.*change).on = false;
  return c;
}

// The improved mode flies the encounter without a contact, keeping more than 0.2 m.
void checkImprovedClears(const safety::Encounter& e) {
  const auto i = safety::fly(e, safety::scenarioFor(e, improved(), {}));
  CHECK(i.summary.collisions == 0);
  CHECK(*i.summary.min_clearance_m > 0.2);
}

recordings::Session flyDescent(const safety::Condition& c, const recordings::Scenario& base) {
  recordings::Scenario sc = base;
  sc.assist = c.assist;
  sc.assist_mode = c.mode;
  sc.improved = c.improved;
  const auto world = trainer::buildWorld(sc);
  const auto sensor = trainer::makeSensor(sc, world);
  DescendingPilot pilot(13.2, sc.vehicle);
  return trainer::runSession(sc, world, pilot, *sensor);
}

}  // namespace

TEST_CASE(
    "mechanism (a): descending onto a block that left the FOV after passing over it: the improved mode "
    "keeps clearance",
    "[functional]") {
  const double top = 2.0;
  recordings::Scenario sc;
  sc.name = "mechanism-a";
  sc.duration_s = 14.0;
  sc.initial_position_W = {0, 0, 3.0};
  sc.initial_velocity_W = {2.0, 0, 0};
  sc.obstacles = {block({12, 0, 0.5 * top}, {4, 3, top})};  // x in [10, 14]
  const auto p = flyDescent(paper(), sc);
  const std::int64_t hit = firstCollision(p);
  REQUIRE(hit >= 0);
  const auto* f = frameAt(p, hit);
  REQUIRE(f);
  // It landed on the roof: over the footprint, at the roof's height.
  CHECK(f->p_WB.x() > 10.0);
  CHECK(f->p_WB.x() < 14.0);
  CHECK(f->p_WB.z() > top);
  CHECK(f->p_WB.z() < top + 0.5);
  // The roof was in view on the way in, and in the last second before the contact no point of it within
  // 1.5 m was inside the camera's view (the frustum of eq 4, by bearings).
  const auto world = trainer::buildWorld(p.scenario);
  int near_points = 0, seen = 0, seen_early = 0;
  for (const auto& g : p.frames) {
    const Eigen::Quaterniond q = vehicle::fromEulerRpy(g.rpy_rad.x(), g.rpy_rad.y(), g.rpy_rad.z());
    for (const auto& pw : world.points_W) {
      const Eigen::Vector3d p_B = q.conjugate() * (pw - g.p_WB);
      if (g.t_s < 2.0) seen_early += inFrustum(p_B) && p_B.norm() < 8.0;
      if (g.tick < hit - 1000 || g.tick > hit || p_B.norm() > 1.5) continue;
      ++near_points;
      seen += inFrustum(p_B);
    }
  }
  CHECK(seen_early > 100);
  CHECK(near_points > 50);
  CHECK(seen == 0);

  const auto i = flyDescent(improved(), sc);
  CHECK(i.summary.collisions == 0);
  CHECK(*i.summary.min_clearance_m > 0.2);
  // With the camera's frustum alone (no 360 deg SOI) the memory is what carries the roof: remembered points
  // entered the field over it.
  const auto camera = flyDescent(improvedWithout(&avoidance::ImprovedParams::omni), sc);
  CHECK(camera.summary.collisions == 0);
  CHECK(*camera.summary.min_clearance_m > 0.2);
  double most_remembered = 0;
  for (const auto& g : camera.frames)
    for (const auto& x : g.extra)
      if (x.name == "assist.n_memory" && x.value) most_remembered = std::max(most_remembered, *x.value);
  CHECK(most_remembered > 20);
  // Memory alone (on the paper's field) is enough for this one.
  const auto all = safety::conditions("paper", true);
  const auto m = std::find_if(all.begin(), all.end(), [](const auto& c) { return c.name == "only:memory"; });
  REQUIRE(m != all.end());
  CHECK(flyDescent(*m, sc).summary.collisions == 0);
}

TEST_CASE(
    "mechanism (b): slow sideways creep into a face under eq 13's dilution: the improved mode keeps "
    "clearance",
    "[functional]") {
  // A wide wall met at 55 deg from its normal, 3 m/s: the field stops the approach along the normal, the
  // pilot keeps pushing, the vehicle slides along the face.
  const double phi = 55.0 * kDeg;
  const Eigen::Vector3d aim(11.5, 0, 1.5), dir(std::cos(phi), std::sin(phi), 0);
  const auto e =
      handMade(aim - 11.5 / std::cos(phi) * dir, aim + 12.0 * dir, 3.0, block({12, 0, 2}, {1, 8, 4}), 30.0);
  const auto p = safety::fly(e, safety::scenarioFor(e, paper(), {}));
  const auto world = trainer::buildWorld(p.scenario);
  // A soft contact: slow, not into the face (its normal is -x), and most of U pushing nothing (v_vo <= 0):
  // eq 13 divides the few points that push by all of them.
  int soft_diluted = 0;
  for (const auto& ev : p.events) {
    if (ev.type != recordings::events::kCollision) continue;
    const auto* f = frameAt(p, ev.tick);
    REQUIRE(f);
    const Eigen::Quaterniond q = vehicle::fromEulerRpy(f->rpy_rad.x(), f->rpy_rad.y(), f->rpy_rad.z());
    const Eigen::Vector3d v_B = q.conjugate() * f->v_WB_W;
    int in_set = 0, pushing = 0;
    for (const auto& pw : world.points_W) {
      const auto pf = avoidance::pointField(p.scenario.field, q.conjugate() * (pw - f->p_WB), v_B);
      in_set += pf.in_set;
      pushing += pf.in_set && pf.v_vo_mps > 0.0;
    }
    const bool soft = f->v_WB_W.norm() < 0.5 && f->v_WB_W.x() < 0.3;
    UNSCOPED_INFO("contact at t " << ev.t_s << ": speed " << f->v_WB_W.norm() << ", U " << in_set
                                  << ", pushing " << pushing);
    soft_diluted += soft && in_set > 20 && pushing < in_set / 2;
  }
  CHECK(soft_diluted >= 1);
  CHECK(p.summary.collisions >= 2);  // and again: many soft contacts

  checkImprovedClears(e);
}

TEST_CASE(
    "mechanism (c): a mover on a constant bearing outside the FOV is never seen: the improved mode's 360 deg "
    "SOI keeps clearance",
    "[functional]") {
  // Crossing #463 of the last session's suite (seed 1): a PAV-sized box crossing square to the path at
  // 2.74 m/s toward a vehicle at 1.31 m/s, timed to meet it: its bearing from the heading, about
  // atan(2.74 / 1.31) = 64 deg, stays beyond the frustum's 49 deg half-angle (a collision course) until it
  // is about a metre away.
  const double v = 1.3067717590628392, u = 2.740080456959636, z = 1.3512887312516118;
  recordings::ObstacleSpec mover = block({7.66426403811899, 17.036084924526467, z}, {1.2, 1.2, 0.6});
  mover.n_points = 121;
  mover.velocity_W = {0.0, -u, 0.0};
  auto e = handMade({0, 0, z}, {22, 0, z}, v, mover, 12.0);
  e.scenario.seed = 917250906092521541ull;  // #463's: the same sampled points
  const auto p = safety::fly(e, safety::scenarioFor(e, paper(), {}));
  const std::int64_t hit = firstCollision(p);
  REQUIRE(hit >= 0);
  // Until 0.3 s before the contact not one of its points was in the frustum (by bearings, world truth).
  const auto world = trainer::buildWorld(p.scenario);
  int near_points = 0, seen = 0;
  for (const auto& g : p.frames) {
    if (g.tick > hit - 300) break;
    const Eigen::Quaterniond q = vehicle::fromEulerRpy(g.rpy_rad.x(), g.rpy_rad.y(), g.rpy_rad.z());
    for (const auto& mp : world.moving_points) {
      const Eigen::Vector3d pw = trainer::poseAt(world, mp.object, g.t_s).p_W + mp.offset_m;
      const Eigen::Vector3d p_B = q.conjugate() * (pw - g.p_WB);
      if (p_B.norm() > 5.0) continue;  // the SOI
      ++near_points;
      seen += inFrustum(p_B);
    }
  }
  CHECK(near_points > 1000);
  CHECK(seen == 0);
  // The improved mode without its 360 deg SOI hits it too (memory cannot keep what was never seen); with it,
  // clearance.
  CHECK(safety::fly(e, safety::scenarioFor(e, improvedWithout(&avoidance::ImprovedParams::omni), {}))
            .summary.collisions >= 1);
  checkImprovedClears(e);
}

TEST_CASE(
    "mechanism (d): eq 11's step at v_vo = 0 undiluted is a relay in front of a face: the improved mode's "
    "ramp stops the ping-pong",
    "[functional]") {
  // A slow approach (1.1 m/s) at a block's face, the careless pilot pushing on: the assist holds the vehicle
  // in front of it, where its drift is a few cm/s and flips the set of approaching points with its sign.
  const auto e = handMade({0, 0.08, 0.8}, {20, 0, 0.8}, 1.1, block({11.7, 0, 0.85}, {3.6, 3.3, 1.7}), 30.0);
  const auto relay =
      safety::fly(e, safety::scenarioFor(e, improvedWithout(&avoidance::ImprovedParams::ramp), {}));
  const auto r = safety::measure(e, 0, relay);
  CHECK(r.reversals > 20);
  // They happen while hovering: at most 0.15 m/s at every reversal of the lateral force (|F_y| > 0.5).
  int last = 0, reversals_slow = 0, reversals_all = 0;
  for (const auto& f : relay.frames) {
    const double fy = f.F_capped_B.y();
    const int sign = fy > 0.5 ? 1 : (fy < -0.5 ? -1 : 0);
    if (sign != 0 && last != 0 && sign != last) {
      ++reversals_all;
      reversals_slow += f.v_WB_W.norm() < 0.15;
    }
    if (sign != 0) last = sign;
  }
  CHECK(reversals_all > 20);
  CHECK(reversals_slow == reversals_all);
  const auto i = safety::fly(e, safety::scenarioFor(e, improved(), {}));
  CHECK(safety::measure(e, 0, i).reversals <= 2);
  CHECK(i.summary.collisions == 0);
}

TEST_CASE(
    "mechanisms (e) and (f): the improved mode's contacts of the suite's first 1000-encounter runs keep "
    "clearance",
    "[functional]") {
  // (e) narrow-gap #908 and #440 of seed 1, 6.0 and 6.6 m/s into a gap: a slew that held the push toward one
  // wall after its cause had gone carried the vehicle into the other (now the force is released at once,
  // tests/avoidance/improved_test.cpp). (f) high #539 of seed 1 and #409 of seed 2: a large building sampled
  // with a fixed count of random points had holes wider than the hull (now a lattice of the faces near the
  // vehicle, safety_test.cpp). Each touched an obstacle in those runs.
  const auto c = recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless;
  for (const auto& [seed, index] :
       {std::pair<std::uint64_t, std::size_t>{1, 908}, {1, 440}, {1, 539}, {2, 409}}) {
    const auto e =
        safety::makeEncounter(seed, index, c, safety::Family(index % 13));  // the 13-family numbering
    const auto s = safety::fly(e, safety::scenarioFor(e, improved(), {}));
    INFO(e.scenario.name << " of seed " << seed);
    CHECK(s.summary.collisions == 0);
    CHECK(*s.summary.min_clearance_m > 0.1);  // 0.21-0.64 m (docs/field.md); each was 0
    CHECK(safety::measure(e, 1, s).reached);
  }
}

TEST_CASE(
    "mechanism (g): near the ground a wall's points above outnumber those below and the field cuts thrust "
    "into a ground it does not see: the ground rule keeps the vehicle off it",
    "[functional]") {
  // Corridor #191 and wall #359, #528 of seed 1: fast along a wall, low (the ground cuts off the wall's
  // points below the vehicle, those above remain), each touched the ground with every other change on.
  const auto c = recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless;
  for (const std::size_t index : {191u, 359u, 528u}) {
    const auto e = safety::makeEncounter(1, index, c, safety::Family(index % 13));  // the 13-family numbering
    INFO(e.scenario.name);
    const auto without =
        safety::fly(e, safety::scenarioFor(e, improvedWithout(&avoidance::ImprovedParams::ground), {}));
    REQUIRE(without.summary.ground_contacts >= 1);
    // In the half second before the first touch the assist was cutting thrust (its correction < 0).
    std::int64_t touch = -1;
    for (const auto& ev : without.events)
      if (ev.type == recordings::events::kGroundContact && touch < 0) touch = ev.tick;
    REQUIRE(touch >= 0);
    double cut = 0.0;
    for (const auto& f : without.frames)
      if (f.tick < touch && f.tick >= touch - 100) cut = std::min(cut, f.avoidance.thrust_n);
    CHECK(cut < -5.0);  // newtons: an eighth of the hover thrust
    const auto with = safety::fly(e, safety::scenarioFor(e, improved(), {}));
    CHECK(with.summary.ground_contacts == 0);
    CHECK(with.summary.collisions == 0);
  }
}

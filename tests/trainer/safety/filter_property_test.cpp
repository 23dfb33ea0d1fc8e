// The safety filter's guarantee as a property (docs/field.md, "The safety filter"): over random static worlds
// (every static family of the suite's generator, the random-geometry ones included, at their own lattice) an
// adversarial pilot that always pushes at full tilt toward the nearest surface, with random stick noise,
// never touches an obstacle or the ground through the filter, and every tick keeps the hull clear of the
// surfaces. Runs through the one runner and ODE, as the suite does. PAV_FILTER_WORLDS sets the count (default
// 240); the closing note gives a run of thousands.
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/random.hpp"
#include "input/pilot.hpp"
#include "recordings/json/pilot_script.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

using namespace pav;

// Pushes at full tilt toward the nearest obstacle surface (the gradient of the true distance, by central
// differences; the ground counts when it is nearer), its thrust toward it too, plus uniform noise on every
// channel; between pushes it holds for a random while, so it meets the surfaces at every speed.
class AdversarialPilot final : public input::Pilot {
 public:
  AdversarialPilot(const trainer::World& world, const vehicle::VehicleModel& model, std::uint64_t seed)
      : world_(world), model_(model), rng_(seed) {}
  input::PilotSample sample(std::int64_t, double t_s, const vehicle::VehicleState& s) override {
    const double hover = model_.mass_kg * model_.gravity_mps2, tilt = model_.limits.max_tilt_rad;
    Eigen::Vector3d toward = Eigen::Vector3d::Zero();
    const auto d = [&](const Eigen::Vector3d& p) {
      return trainer::distanceToObstacles(world_, t_s, p).value_or(std::numeric_limits<double>::infinity());
    };
    const double here = d(s.p_WB);
    if (std::isfinite(here)) {
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = 1e-3;
        toward[k] = -(d(s.p_WB + e) - d(s.p_WB - e));
      }
    }
    if (s.p_WB.z() < here || toward.norm() < 1e-9) toward = -Eigen::Vector3d::UnitZ();
    toward.normalize();
    const double yaw = vehicle::eulerRpy(s.q_WB).z();
    const Eigen::Vector2d h(std::cos(yaw) * toward.x() + std::sin(yaw) * toward.y(),
                            -std::sin(yaw) * toward.x() + std::cos(yaw) * toward.y());
    input::PilotSample out;
    const double n = rng_.uniform(-0.15, 0.15), m = rng_.uniform(-0.15, 0.15);
    out.command.pitch_rad = std::clamp(tilt * h.x() + n, -tilt, tilt);
    out.command.roll_rad = std::clamp(-tilt * h.y() + m, -tilt, tilt);
    out.command.thrust_n =
        std::clamp(hover * (1.0 + 0.8 * toward.z()) / std::cos(tilt) + rng_.uniform(-3.0, 3.0), 0.0,
                   model_.limits.max_thrust_n);
    return out;
  }
  input::PilotInfo info() const override { return {"adversarial", "", "", ""}; }

 private:
  const trainer::World& world_;
  vehicle::VehicleModel model_;
  core::Rng rng_;
};

bool staticFamily(safety::Family f) {
  return f != safety::Family::kOvertake && f != safety::Family::kCrossing && f != safety::Family::kMovers &&
         f != safety::Family::kGusts;  // movers and wind are outside the guarantee's assumptions
}

}  // namespace

TEST_CASE("filter property: an adversarial pilot never reaches a static surface through the filter",
          "[functional]") {
  const auto careless = recordings::loadPilotScript(PAV_SOURCE_DIR "/assets/pilots/careless.json").careless;
  const auto conds = safety::conditions("filter", false);
  const char* env = std::getenv("PAV_FILTER_WORLDS");
  const int worlds = env ? std::atoi(env) : 240;
  int flown = 0, touched = 0, grounded = 0, breaches = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; flown < worlds; ++i) {
    const auto e = safety::makeEncounter(4242, i, careless);
    if (!staticFamily(e.family)) continue;
    auto sc = safety::scenarioFor(e, conds[1], {});
    // Start nearer: 3 m short of where the straight path first meets a surface, at the encounter's speed.
    sc.duration_s = 8.0;
    const trainer::World world = trainer::buildWorld(sc);
    Eigen::Vector3d dir = sc.initial_velocity_W.normalized();
    double s = 0.0;
    while (s < 60.0) {
      const auto dd = trainer::distanceToObstacles(world, 0.0, sc.initial_position_W + s * dir);
      if (dd && *dd < 3.0) break;
      s += 0.1;
    }
    sc.initial_position_W += std::max(0.0, s - 0.5) * dir;
    if (const auto dd = trainer::distanceToObstacles(world, 0.0, sc.initial_position_W);
        dd && *dd < sc.vehicle.arm_radius_m + 1.0)
      continue;  // the start itself too near (a cluster's block beside the path)
    const auto sensor = trainer::makeSensor(sc, world);
    AdversarialPilot pilot(world, sc.vehicle, core::mixSeed(77, i));
    const auto session = trainer::runSession(sc, world, pilot, *sensor);
    ++flown;
    INFO(sc.name << " (world " << i << ")");
    CHECK(session.summary.collisions == 0);
    touched += session.summary.collisions > 0;
    grounded += session.summary.ground_contacts > 0;
    for (const auto& ev : session.events) breaches += ev.type == recordings::events::kFilterBreach;
    for (const auto& f : session.frames)
      if (f.clearance_m) closest = std::min(closest, *f.clearance_m);
  }
  INFO("worlds " << flown << ", closest hull clearance " << closest << " m, breaches " << breaches);
  CHECK(touched == 0);
  CHECK(grounded == 0);
  CHECK(closest > 0.0);
  CHECK(flown == worlds);
}

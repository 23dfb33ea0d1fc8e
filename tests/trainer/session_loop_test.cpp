#include "trainer/session_loop.hpp"

#include <catch2/catch.hpp>

#include "recordings/scenario.hpp"
#include "trainer/world.hpp"

namespace {

const pav::recordings::Scenario& headon() {
  static const auto s = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
  return s;
}

}  // namespace

TEST_CASE("the paper's head-on case: slows at the SOI, stops short, climbs over, flies on", "[functional]") {
  const auto session = pav::trainer::runSession(headon());
  const auto& m = session.summary;
  REQUIRE(m.stop);
  CHECK(m.stop->stopped);
  CHECK(m.stop->clearance_m > 0.5);  // stopped short of the cube, not against it
  CHECK(m.climbed_over);
  CHECK(m.passed_obstacles);
  CHECK(m.collisions == 0);
  CHECK(m.ground_contacts == 0);
  // Before the SOI the correction is zero; the first slowing comes with the first point in the SOI.
  bool seen_soi = false;
  for (const auto& f : session.frames) {
    if (f.n_in_soi > 0) seen_soi = true;
    if (!seen_soi) {
      REQUIRE(f.avoidance.pitch_rad == 0.0);
      REQUIRE(f.F_rep_B.isZero(0.0));
    }
  }
  CHECK(seen_soi);
  REQUIRE(!session.events.empty());
  CHECK(session.events.front().type == "soi_enter");
}

TEST_CASE("without the assist the careless approach hits the cube", "[functional]") {
  auto sc = headon();
  sc.assist = false;
  sc.duration_s = 10.0;
  const auto session = pav::trainer::runSession(sc);
  CHECK(session.summary.collisions >= 1);
  CHECK_FALSE(session.summary.climbed_over);
}

TEST_CASE("same scenario, same frames: bit-identical runs", "[functional]") {
  auto sc = headon();
  sc.duration_s = 8.0;
  const auto a = pav::trainer::runSession(sc);
  const auto b = pav::trainer::runSession(sc);
  REQUIRE(a.frames.size() == b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    REQUIRE(a.frames[i].p_WB == b.frames[i].p_WB);
    REQUIRE(a.frames[i].F_rep_B == b.frames[i].F_rep_B);
    REQUIRE(a.frames[i].total.pitch_rad == b.frames[i].total.pitch_rad);
  }
  sc.seed = 2;  // another seed, another cloud
  const auto c = pav::trainer::runSession(sc);
  CHECK(c.frames.back().p_WB != a.frames.back().p_WB);
}

TEST_CASE("the world samples its points inside the boxes, seeded", "[unit]") {
  auto sc = headon();
  const auto w = pav::trainer::buildWorld(sc);
  REQUIRE(w.points_W.size() == 500);
  const auto& o = sc.obstacles[0];
  for (const auto& p : w.points_W) REQUIRE(((p - o.center_W).cwiseAbs() - 0.5 * o.size_m).maxCoeff() <= 1e-12);
  sc.obstacles[0].sampling = pav::recordings::ObstacleSpec::Sampling::kSurface;
  for (const auto& p : pav::trainer::buildWorld(sc).points_W) {
    REQUIRE(((p - o.center_W).cwiseAbs() - 0.5 * o.size_m).cwiseAbs().minCoeff() <= 1e-12);  // on a face
  }
  CHECK(pav::trainer::distanceToBoxes(w.boxes, Eigen::Vector3d(8.0, 0.0, 1.0)).value() == Approx(3.0));
  CHECK(pav::trainer::distanceToBoxes(w.boxes, o.center_W).value() == 0.0);
}

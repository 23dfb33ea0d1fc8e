#include "trainer/world.hpp"

#include <algorithm>

#include "trainer/rng.hpp"

namespace pav::trainer {
namespace {

Eigen::Vector3d samplePoint(Rng& rng, const recordings::ObstacleSpec& o) {
  const Eigen::Vector3d half = 0.5 * o.size_m;
  Eigen::Vector3d u(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
  if (o.sampling == recordings::ObstacleSpec::Sampling::kSurface) {
    // Pick a face with probability proportional to its area, then a point on it.
    const Eigen::Vector3d s = o.size_m;
    const double areas[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
    double pick = rng.uniform(0.0, areas[0] + areas[1] + areas[2]);
    int axis = 0;
    while (axis < 2 && pick >= areas[axis]) pick -= areas[axis++];
    u[axis] = rng.uniform() < 0.5 ? -1.0 : 1.0;
  }
  return o.center_W + u.cwiseProduct(half);
}

}  // namespace

World buildWorld(const recordings::Scenario& scenario) {
  World world;
  Rng rng(scenario.seed);
  for (const auto& o : scenario.obstacles) {
    world.boxes.push_back({o.id, o.center_W, o.size_m});
    for (int i = 0; i < o.n_points; ++i) world.points_W.push_back(samplePoint(rng, o));
  }
  return world;
}

std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W) {
  std::optional<double> best;
  for (const auto& b : boxes) {
    const Eigen::Vector3d outside = ((p_W - b.center_W).cwiseAbs() - 0.5 * b.size_m).cwiseMax(0.0);
    const double d = outside.norm();
    best = best ? std::min(*best, d) : d;
  }
  return best;
}

}  // namespace pav::trainer

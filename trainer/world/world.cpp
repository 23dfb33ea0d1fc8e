#include "trainer/world/world.hpp"

#include <algorithm>
#include <cmath>

#include "trainer/world/rng.hpp"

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

std::vector<Part> shapeParts(recordings::ObstacleSpec::Shape shape, const Eigen::Vector3d& s) {
  if (shape == recordings::ObstacleSpec::Shape::kBox) return {{Eigen::Vector3d::Zero(), s}};
  // A person standing in the box, facing along x: proportions of a 1.75 m adult, arms hanging at the sides.
  const double w = s.y(), d = s.x(), h = s.z();
  const auto part = [&](double y, double z, double pw, double pd, double ph) {
    return Part{Eigen::Vector3d(0.0, y * w, (z - 0.5) * h), Eigen::Vector3d(pd * d, pw * w, ph * h)};
  };
  return {
      part(-0.16, 0.26, 0.28, 0.6, 0.52),   // right leg
      part(0.16, 0.26, 0.28, 0.6, 0.52),    // left leg
      part(0.0, 0.675, 0.64, 0.8, 0.33),    // torso
      part(-0.41, 0.64, 0.18, 0.5, 0.36),   // right arm
      part(0.41, 0.64, 0.18, 0.5, 0.36),    // left arm
      part(0.0, 0.92, 0.3, 0.7, 0.16),      // head and neck
  };
}

Eigen::Vector3d centerAt(const recordings::ObstacleSpec& o, double t) {
  if (o.waypoints.empty()) return o.center_W + o.velocity_W * t;
  const auto& w = o.waypoints;
  if (o.loop) {
    const double t0 = w.front().t_s, period = w.back().t_s - t0;
    t = t0 + std::fmod(std::fmod(t - t0, period) + period, period);
  }
  if (t <= w.front().t_s) return w.front().center_W;
  if (t >= w.back().t_s) return w.back().center_W;
  const auto next = std::upper_bound(w.begin(), w.end(), t, [](double v, const auto& p) { return v < p.t_s; });
  const auto prev = next - 1;
  const double a = (t - prev->t_s) / (next->t_s - prev->t_s);
  return prev->center_W + a * (next->center_W - prev->center_W);
}

Eigen::Vector3d velocityAt(const recordings::ObstacleSpec& o, double t) {
  if (o.waypoints.empty()) return o.velocity_W;
  const auto& w = o.waypoints;
  if (o.loop) {
    const double t0 = w.front().t_s, period = w.back().t_s - t0;
    t = t0 + std::fmod(std::fmod(t - t0, period) + period, period);
  } else if (t < w.front().t_s || t >= w.back().t_s) {
    return Eigen::Vector3d::Zero();
  }
  auto next = std::upper_bound(w.begin(), w.end(), t, [](double v, const auto& p) { return v < p.t_s; });
  if (next == w.end()) next = w.end() - 1;
  const auto prev = next - 1;
  return (next->center_W - prev->center_W) / (next->t_s - prev->t_s);
}

World buildWorld(const recordings::Scenario& scenario) {
  World world;
  Rng rng(scenario.seed);
  Rng look(scenario.seed ^ 0x7e47u);  // texture patches: a stream of its own, so the points stay as they were
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    const auto& o = scenario.obstacles[k];
    WorldObject obj;
    obj.spec = &o;
    obj.parts = shapeParts(o.shape, o.size_m);
    obj.label = static_cast<std::uint8_t>(std::min<std::size_t>(k + 1, 254));
    obj.texture_offset = Eigen::Vector2d(look.uniform(), look.uniform());
    for (const auto& p : obj.parts) {
      if (o.moving()) world.moving_boxes.push_back({k, {o.id, p.offset_m, p.size_m}});
      else world.boxes.push_back({o.id, o.center_W + p.offset_m, p.size_m});
    }
    for (int i = 0; i < o.n_points; ++i) {
      const Eigen::Vector3d p_W = samplePoint(rng, o);
      if (o.moving()) world.moving_points.push_back({k, p_W - o.center_W});
      else world.points_W.push_back(p_W);
    }
    world.objects.push_back(std::move(obj));
  }
  return world;
}

std::vector<vehicle::Box> movingBoxesAt(const World& world, double t) {
  std::vector<vehicle::Box> at;
  at.reserve(world.moving_boxes.size());
  for (const auto& m : world.moving_boxes) {
    vehicle::Box b = m.box;
    b.center_W += centerAt(*world.objects[m.object].spec, t);
    at.push_back(b);
  }
  return at;
}

namespace {

double distanceToBox(const Eigen::Vector3d& center_W, const Eigen::Vector3d& size_m, const Eigen::Vector3d& p_W) {
  return ((p_W - center_W).cwiseAbs() - 0.5 * size_m).cwiseMax(0.0).norm();
}

}  // namespace

std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W) {
  std::optional<double> best;
  for (const auto& b : boxes) {
    const double d = distanceToBox(b.center_W, b.size_m, p_W);
    best = best ? std::min(*best, d) : d;
  }
  return best;
}

std::optional<double> distanceToObstacles(const World& world, double t, const Eigen::Vector3d& p_W) {
  std::optional<double> best = distanceToBoxes(world.boxes, p_W);
  for (const auto& m : world.moving_boxes) {
    const double d = distanceToBox(centerAt(*world.objects[m.object].spec, t) + m.box.center_W, m.box.size_m, p_W);
    best = best ? std::min(*best, d) : d;
  }
  return best;
}

}  // namespace pav::trainer

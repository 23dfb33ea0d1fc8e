#include "trainer/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/random.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/scenario/polygon.hpp"
#include "trainer/world/city.hpp"
#include "trainer/world/traffic.hpp"

namespace pav::trainer {
namespace {

Eigen::Vector3d samplePoint(core::Rng& rng, const recordings::ObstacleSpec& o) {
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

// The labels are 16 bit: 0 is the sky, 0xFFFF the ground (trainer/render/gl/render.hpp).
constexpr std::size_t kMaxObjects = 0xFFFE;

double distanceToBox(const Eigen::Vector3d& center_W, const Eigen::Vector3d& size_m,
                     const Eigen::Vector3d& p_W) {
  return ((p_W - center_W).cwiseAbs() - 0.5 * size_m).cwiseMax(0.0).norm();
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
      part(-0.16, 0.26, 0.28, 0.6, 0.52),  // right leg
      part(0.16, 0.26, 0.28, 0.6, 0.52),   // left leg
      part(0.0, 0.675, 0.64, 0.8, 0.33),   // torso
      part(-0.41, 0.64, 0.18, 0.5, 0.36),  // right arm
      part(0.41, 0.64, 0.18, 0.5, 0.36),   // left arm
      part(0.0, 0.92, 0.3, 0.7, 0.16),     // head and neck
  };
}

ObjectPose poseAt(const MotionScript& m, double t) {
  if (t < m.active_from_s || t >= m.active_until_s) return {m.parked_W, Eigen::Vector3d::Zero()};
  if (m.path) {
    const recordings::PathSample s = recordings::pathAt(*m.path, t);
    return {s.p_W, s.v_W};
  }
  if (m.waypoints.empty()) return {m.center_W + m.velocity_W * t, m.velocity_W};
  const auto& w = m.waypoints;
  if (m.loop) {
    const double t0 = w.front().t_s, period = w.back().t_s - t0;
    t = t0 + std::fmod(std::fmod(t - t0, period) + period, period);
  }
  const auto after = [&](double at) {
    return std::upper_bound(w.begin(), w.end(), at, [](double v, const auto& p) { return v < p.t_s; });
  };
  ObjectPose pose;
  // Position: held at either end; velocity: zero while held (a looping path is never held).
  if (t <= w.front().t_s) {
    pose.p_W = w.front().center_W;
  } else if (t >= w.back().t_s) {
    pose.p_W = w.back().center_W;
  } else {
    const auto next = after(t);
    const auto prev = next - 1;
    const double a = (t - prev->t_s) / (next->t_s - prev->t_s);
    pose.p_W = prev->center_W + a * (next->center_W - prev->center_W);
  }
  if (m.loop || (t >= w.front().t_s && t < w.back().t_s)) {
    auto next = after(t);
    if (next == w.end()) next = w.end() - 1;
    const auto prev = next - 1;
    pose.v_W = (next->center_W - prev->center_W) / (next->t_s - prev->t_s);
  }
  return pose;
}

BoxGrid::BoxGrid(std::vector<Aabb> boxes, std::vector<std::uint32_t> ids)
    : boxes_(std::move(boxes)), ids_(std::move(ids)) {
  if (ids_.empty()) {
    ids_.resize(boxes_.size());
    for (std::size_t i = 0; i < ids_.size(); ++i) ids_[i] = static_cast<std::uint32_t>(i);
  }
  if (boxes_.empty()) return;
  Eigen::Vector2d lo = boxes_.front().min_W.head<2>(), hi = boxes_.front().max_W.head<2>();
  double extent_sum = 0.0;
  for (const auto& b : boxes_) {
    lo = lo.cwiseMin(b.min_W.head<2>());
    hi = hi.cwiseMax(b.max_W.head<2>());
    extent_sum += (b.max_W - b.min_W).head<2>().maxCoeff();
  }
  const double n = static_cast<double>(boxes_.size());
  const Eigen::Vector2d span = (hi - lo).cwiseMax(1e-9);
  // A box should overlap few cells, a cell hold few boxes.
  cell_m_ = std::max({extent_sum / n, std::sqrt(span.x() * span.y() / n), 1e-3});
  // Cap the cell count near four per box (a long thin world would otherwise get a cell per metre).
  const double cap = 4.0 * n + 64.0;
  while (std::ceil(span.x() / cell_m_) * std::ceil(span.y() / cell_m_) > cap) cell_m_ *= 1.25;
  origin_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(span.x() / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(span.y() / cell_m_)));
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // Two passes (count, then fill): one array of items, cell by cell.
  std::vector<std::uint32_t> count(cells + 1, 0);
  const auto each_cell = [&](const Aabb& b, auto&& f) {
    for (int y = cellY(b.min_W.y()); y <= cellY(b.max_W.y()); ++y) {
      for (int x = cellX(b.min_W.x()); x <= cellX(b.max_W.x()); ++x) {
        f(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x));
      }
    }
  };
  for (const auto& b : boxes_) each_cell(b, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  items_.resize(cell_start_.back());
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    each_cell(boxes_[i], [&](std::size_t c) { items_[count[c]++] = static_cast<std::uint32_t>(i); });
  }
}

int BoxGrid::cellX(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_m_)), 0, nx_ - 1);
}

int BoxGrid::cellY(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_m_)), 0, ny_ - 1);
}

void BoxGrid::within(const Eigen::Vector3d& p_W, double r_m, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (boxes_.empty() || !(r_m >= 0.0) || !p_W.allFinite()) return;
  const double x_hi = origin_.x() + nx_ * cell_m_, y_hi = origin_.y() + ny_ * cell_m_;
  if (p_W.x() + r_m < origin_.x() || p_W.x() - r_m > x_hi || p_W.y() + r_m < origin_.y() ||
      p_W.y() - r_m > y_hi) {
    return;
  }
  const double r2 = r_m * r_m;
  for (int y = cellY(p_W.y() - r_m); y <= cellY(p_W.y() + r_m); ++y) {
    for (int x = cellX(p_W.x() - r_m); x <= cellX(p_W.x() + r_m); ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const Aabb& b = boxes_[items_[k]];
        if ((b.min_W - p_W).cwiseMax(p_W - b.max_W).cwiseMax(0.0).squaredNorm() <= r2)
          out.push_back(ids_[items_[k]]);
      }
    }
  }
  // A box over several cells was found in each.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

namespace {

// The world as it is built: objects in label order (the scenario's obstacles, the city's buildings, the
// traffic PAVs), the static boxes the grid will index, and the stream of texture offsets.
struct WorldBuilder {
  World world;
  core::Rng look;  // texture patches: a stream of its own, so the points stay as they were
  std::vector<Aabb> static_boxes;
  std::vector<std::uint32_t> static_ids;

  explicit WorldBuilder(std::uint64_t seed) : look(seed ^ 0x7e47u) {}
  void addObstacle(std::size_t k, const recordings::ObstacleSpec& o, core::Rng& rng);
  void addBuilding(const recordings::BuildingSpec& b, const recordings::CitySpec& city);
  void addTrafficPav(std::size_t i, const recordings::TrafficPavSpec& p, core::Rng& points);
};

void WorldBuilder::addObstacle(std::size_t k, const recordings::ObstacleSpec& o, core::Rng& rng) {
  WorldObject obj;
  obj.id = o.id;
  obj.parts = shapeParts(o.shape, o.size_m);
  obj.size_m = o.size_m;
  obj.look.textured = o.textured;
  obj.look.albedo = o.albedo;
  obj.look.texture_offset = Eigen::Vector2d(look.uniform(), look.uniform());
  obj.motion.center_W = o.center_W;
  obj.motion.velocity_W = o.velocity_W;
  obj.motion.waypoints = o.waypoints;
  obj.motion.loop = o.loop;
  obj.label = static_cast<std::uint16_t>(k + 1);
  const bool moving = obj.moving();
  obj.boxes.first = moving ? world.moving_boxes.size() : world.boxes.size();
  obj.boxes.count = obj.parts.size();
  for (const auto& p : obj.parts) {
    if (moving)
      world.moving_boxes.push_back({k, o.id, p.offset_m, p.size_m});
    else
      world.boxes.push_back({o.id, o.center_W + p.offset_m, p.size_m});
  }
  obj.points.first = moving ? world.moving_points.size() : world.points_W.size();
  obj.points.count = static_cast<std::size_t>(std::max(o.n_points, 0));
  for (int i = 0; i < o.n_points; ++i) {
    const Eigen::Vector3d p_W = samplePoint(rng, o);
    if (moving)
      world.moving_points.push_back({k, p_W - o.center_W});
    else
      world.points_W.push_back(p_W);
  }
  if (!moving) {
    // The grid's box holds the parts and the points alike (the points fill the size box).
    Aabb b{o.center_W - 0.5 * o.size_m, o.center_W + 0.5 * o.size_m};
    for (const auto& p : obj.parts) {
      b.min_W = b.min_W.cwiseMin(o.center_W + p.offset_m - 0.5 * p.size_m);
      b.max_W = b.max_W.cwiseMax(o.center_W + p.offset_m + 0.5 * p.size_m);
    }
    static_ids.push_back(static_cast<std::uint32_t>(k));
    static_boxes.push_back(b);
  }
  world.objects.push_back(std::move(obj));
}

void WorldBuilder::addBuilding(const recordings::BuildingSpec& b, const recordings::CitySpec& city) {
  const std::size_t k = world.objects.size();
  WorldObject obj;
  obj.id = b.id;
  const Eigen::Vector3d size(b.size_m.x(), b.size_m.y(), b.top_m - b.base_m);
  const Eigen::Vector3d center(b.center_W.x(), b.center_W.y(), 0.5 * (b.base_m + b.top_m));
  if (b.prism()) {  // over a footprint: a prism and its mesh, no box (center and size: its bounds)
    obj.prism = static_cast<int>(world.prisms.size());
    world.prisms.push_back({recordings::counterClockwise(b.footprint_W), b.base_m, b.top_m});
    world.meshes.push_back(prismMesh(b.id, world.prisms.back()));
  } else {
    obj.parts = {{Eigen::Vector3d::Zero(), size}};
  }
  obj.size_m = size;
  obj.look.textured = city.textured;
  obj.look.albedo = city.albedo;
  obj.look.texture_offset = Eigen::Vector2d(look.uniform(), look.uniform());
  obj.motion.center_W = center;
  obj.label = static_cast<std::uint16_t>(k + 1);
  obj.boxes = {world.boxes.size(), b.prism() ? 0u : 1u};
  obj.points = {world.points_W.size(), 0};
  obj.face_spacing_m = city.point_spacing_m;
  if (!b.prism()) world.boxes.push_back({b.id, center, size});
  static_ids.push_back(static_cast<std::uint32_t>(k));
  static_boxes.push_back({center - 0.5 * size, center + 0.5 * size});
  world.objects.push_back(std::move(obj));
}

void WorldBuilder::addTrafficPav(std::size_t i, const recordings::TrafficPavSpec& p, core::Rng& points) {
  const std::size_t k = world.objects.size();
  WorldObject obj;
  obj.id = p.id;
  obj.parts = {{Eigen::Vector3d::Zero(), p.size_m}};
  obj.size_m = p.size_m;
  obj.look.albedo = 0.35;  // dark hulls against the sky and the facades
  obj.look.texture_offset = Eigen::Vector2d(look.uniform(), look.uniform());
  obj.motion = trafficMotion(p, i);
  obj.label = static_cast<std::uint16_t>(k + 1);
  obj.boxes = {world.moving_boxes.size(), 1};
  world.moving_boxes.push_back({k, p.id, Eigen::Vector3d::Zero(), p.size_m});
  obj.points = {world.moving_points.size(), static_cast<std::size_t>(p.points)};
  recordings::ObstacleSpec shape;
  shape.center_W = Eigen::Vector3d::Zero();
  shape.size_m = p.size_m;
  shape.sampling = recordings::ObstacleSpec::Sampling::kSurface;
  for (int n = 0; n < p.points; ++n) world.moving_points.push_back({k, samplePoint(points, shape)});
  world.objects.push_back(std::move(obj));
}

}  // namespace

World buildWorld(const recordings::Scenario& scenario) {
  const std::vector<recordings::BuildingSpec> buildings = cityBuildings(scenario.city);
  if (scenario.obstacles.size() + buildings.size() > kMaxObjects) {
    throw recordings::ConfigError(
        "scenario " + scenario.name, "obstacles + city.buildings + city.grid",
        std::to_string(scenario.obstacles.size()) + " + " + std::to_string(buildings.size()),
        "at most " + std::to_string(kMaxObjects) +
            " obstacles and buildings together (render labels are 16 bit)");
  }
  WorldBuilder w(scenario.seed);
  core::Rng rng(scenario.seed);
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) w.addObstacle(k, scenario.obstacles[k], rng);
  // The city: static boxes after the obstacles, so the obstacles keep their points, looks and labels.
  w.world.n_buildings = buildings.size();
  w.world.face_range_m = scenario.city.point_range_m;
  for (const auto& b : buildings) w.addBuilding(b, scenario.city);
  // Traffic: moving boxes after the city, their points from a stream of their own.
  const std::vector<recordings::TrafficPavSpec> pavs = trafficPavs(scenario);
  if (w.world.objects.size() + pavs.size() > kMaxObjects) {
    throw recordings::ConfigError("scenario " + scenario.name, "traffic", std::to_string(pavs.size()),
                                  "at most " + std::to_string(kMaxObjects) +
                                      " obstacles, buildings and PAVs (render labels are 16 bit)");
  }
  w.world.traffic.first = w.world.objects.size();
  w.world.traffic.count = pavs.size();
  core::Rng traffic_points(core::mixSeed(scenario.seed, 0x7aff1cu));
  for (std::size_t i = 0; i < pavs.size(); ++i) w.addTrafficPav(i, pavs[i], traffic_points);
  w.world.grid = BoxGrid(std::move(w.static_boxes), std::move(w.static_ids));
  w.world.traffic_index = TrafficIndex(w.world.objects, w.world.traffic);
  for (std::size_t k = 0; k < w.world.nObstacles(); ++k) {
    if (w.world.objects[k].moving()) w.world.moving_obstacles.push_back(static_cast<std::uint32_t>(k));
  }
  w.world.obstacle_index = TrafficIndex(w.world.objects, w.world.moving_obstacles, 0.0, scenario.duration_s);
  return std::move(w.world);
}

std::vector<vehicle::Box> movingBoxesAt(const World& world, double t) {
  std::vector<vehicle::Box> at;
  at.reserve(world.moving_boxes.size());
  for (const auto& m : world.moving_boxes)
    at.push_back({m.id, poseAt(world, m.object, t).p_W + m.offset_m, m.size_m});
  return at;
}

std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W) {
  std::optional<double> best;
  for (const auto& b : boxes) {
    const double d = distanceToBox(b.center_W, b.size_m, p_W);
    best = best ? std::min(*best, d) : d;
  }
  return best;
}

std::optional<double> distanceToObstacles(const World& world, double t, const Eigen::Vector3d& p_W) {
  std::optional<double> best = world.grid.nearest(p_W, [&](std::uint32_t object) {
    if (const int k = world.objects[object].prism; k >= 0) {
      const Prism& pr = world.prisms[static_cast<std::size_t>(k)];
      return recordings::distanceToPrism(pr.footprint_W, pr.base_m, pr.top_m, p_W);
    }
    const Span& parts = world.objects[object].boxes;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = parts.first; i < parts.first + parts.count; ++i) {
      d = std::min(d, distanceToBox(world.boxes[i].center_W, world.boxes[i].size_m, p_W));
    }
    return d;
  });
  const auto movingDistance = [&](std::size_t object) {
    const WorldObject& obj = world.objects[object];
    const Eigen::Vector3d c = poseAt(world, object, t).p_W;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = obj.boxes.first; i < obj.boxes.first + obj.boxes.count; ++i) {
      const MovingBox& m = world.moving_boxes[i];
      d = std::min(d, distanceToBox(c + m.offset_m, m.size_m, p_W));
    }
    return d;
  };
  // The scenario's moving obstacles through their index during its duration (one by one at other times);
  // the traffic PAVs through theirs (one that is not flying is parked out of the world: no obstacle).
  if (world.obstacle_index.bucket(t) >= 0) {
    const double inf = std::numeric_limits<double>::infinity();
    const double d = world.obstacle_index.nearest(t, p_W, movingDistance, best.value_or(inf));
    if (std::isfinite(d)) best = best ? std::min(*best, d) : d;
  } else {
    for (const std::uint32_t k : world.moving_obstacles) {
      const double d = movingDistance(k);
      best = best ? std::min(*best, d) : d;
    }
  }
  if (!world.traffic_index.empty()) {
    const double inf = std::numeric_limits<double>::infinity();
    const double d = world.traffic_index.nearest(
        t, p_W,
        [&](std::uint32_t object) {
          const MotionScript& m = world.objects[object].motion;
          return t >= m.active_from_s && t < m.active_until_s ? movingDistance(object) : inf;
        },
        best.value_or(inf));
    if (std::isfinite(d)) best = best ? std::min(*best, d) : d;
  }
  return best;
}

vehicle::Mesh prismMesh(int id, const Prism& pr) {
  vehicle::Mesh m;
  m.id = id;
  const auto& f = pr.footprint_W;
  const int n = static_cast<int>(f.size());
  for (const auto& q : f) m.vertices_W.emplace_back(q.x(), q.y(), pr.base_m);  // 0 .. n-1: the floor
  for (const auto& q : f) m.vertices_W.emplace_back(q.x(), q.y(), pr.top_m);   // n .. 2n-1: the roof
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;  // counter-clockwise footprint: outward is to the right of i -> j
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  for (const auto& t : recordings::triangulate(f)) {
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // the roof, seen from above
    m.triangles.push_back({t[0], t[2], t[1]});              // the floor, seen from below
  }
  return m;
}

void appendPrismPoints(const Prism& pr, double spacing, bool with_bottom, const Eigen::Vector3d& p,
                       double range, std::vector<Eigen::Vector3d>& out) {
  const double r2 = range * range;
  const auto& f = pr.footprint_W;
  const double height = pr.top_m - pr.base_m;
  const int nv = std::max(1, static_cast<int>(std::ceil(height / spacing)));
  const double sv = height / nv;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Eigen::Vector2d a = f[i], b = f[(i + 1) % f.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (!(len > 0.0)) continue;
    const Eigen::Vector2d u = e / len, out_n(u.y(), -u.x());  // outward: right of a counter-clockwise edge
    const double d = out_n.dot(p.head<2>() - a);
    if (!(d > 0.0) || d * d > r2) continue;  // its outside faces the vehicle, within range
    const int nu = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    const double su = len / nu;
    for (int j = 0; j < nv; ++j) {
      const double z = pr.base_m + (j + 0.5) * sv;
      for (int k = 0; k < nu; ++k) {
        const Eigen::Vector2d q = a + ((k + 0.5) * su) * u;
        const Eigen::Vector3d w(q.x(), q.y(), z);
        if ((w - p).squaredNorm() <= r2) out.push_back(w);
      }
    }
  }
  // Roof and floor: a world-fixed grid of cells of half the spacing; a cell's sample is its centre when that
  // lies inside the footprint, else the footprint's boundary point nearest the centre when the cell can
  // reach the footprint (the centre within half the cell's diagonal of the boundary). Every spot q of the
  // roof is then within spacing / sqrt 2 of a sample, as on the walls: q's cell has its centre c within
  // h = spacing / (2 sqrt 2) of q; inside, c is the sample; outside, the boundary lies between c and q, so
  // the nearest boundary point b is within h of c and |q - b| <= 2 h (docs/field.md, the filter's lattice).
  const double cell = 0.5 * spacing, reach = cell / std::sqrt(2.0);
  const auto nearestOnBoundary = [&](const Eigen::Vector2d& c, double& d2) {
    Eigen::Vector2d best = f.front();
    d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Eigen::Vector2d a = f[i], e = f[(i + 1) % f.size()] - a;
      const double ee = e.squaredNorm();
      const double t = ee > 0.0 ? std::clamp((c - a).dot(e) / ee, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d q = a + t * e;
      const double dd = (q - c).squaredNorm();
      if (dd < d2) d2 = dd, best = q;
    }
    return best;
  };
  for (int side = 0; side < 2; ++side) {
    const double z = side == 0 ? pr.top_m : pr.base_m;
    if (side == 1 && !with_bottom) continue;
    const double d = side == 0 ? p.z() - z : z - p.z();
    if (!(d > 0.0) || d * d > r2) continue;
    const double rr = std::sqrt(r2 - d * d);
    // The cells within rr of p's foot, and within the footprint's bounds (plus a cell).
    Eigen::Vector2d fl = f.front(), fh = fl;
    for (const auto& q : f) fl = fl.cwiseMin(q), fh = fh.cwiseMax(q);
    const auto lo = [&](int a) {
      return static_cast<long long>(std::floor((std::max(p[a] - rr, fl[a] - cell) / cell)));
    };
    const auto hi = [&](int a) {
      return static_cast<long long>(std::ceil((std::min(p[a] + rr, fh[a] + cell) / cell)));
    };
    for (long long gy = lo(1); gy <= hi(1); ++gy) {
      for (long long gx = lo(0); gx <= hi(0); ++gx) {
        const Eigen::Vector2d c((static_cast<double>(gx) + 0.5) * cell,
                                (static_cast<double>(gy) + 0.5) * cell);
        Eigen::Vector2d q = c;
        if (!recordings::insidePolygon(f, c)) {
          double d2 = 0.0;
          q = nearestOnBoundary(c, d2);
          if (d2 > reach * reach) continue;
        }
        const Eigen::Vector3d w(q.x(), q.y(), z);
        if ((w - p).squaredNorm() <= r2) out.push_back(w);
      }
    }
  }
}

double sampledCoverage_m(const World& world) {
  double worst = 0.0;
  for (const WorldObject& obj : world.objects) {
    if (obj.points.count == 0 || obj.parts.empty()) continue;
    const bool moving = obj.moving();
    std::vector<Eigen::Vector3d> pts;  // in the object's frame (offsets from its centre)
    pts.reserve(obj.points.count);
    for (std::size_t i = obj.points.first; i < obj.points.first + obj.points.count; ++i)
      pts.push_back(moving ? world.moving_points[i].offset_m
                           : Eigen::Vector3d(world.points_W[i] - obj.motion.center_W));
    double area = 0.0;
    for (const Part& p : obj.parts)
      area += 2.0 * (p.size_m.x() * p.size_m.y() + p.size_m.y() * p.size_m.z() + p.size_m.x() * p.size_m.z());
    // A 5 cm grid of spots, coarser where the brute force would pass 5e7 distances.
    const double step = std::max(0.05, std::sqrt(area * static_cast<double>(pts.size()) / 5e7));
    const auto inside = [&](const Eigen::Vector3d& q, const Part* self) {
      for (const Part& p : obj.parts) {
        if (&p == self) continue;
        if (((q - p.offset_m).cwiseAbs() - 0.5 * p.size_m).maxCoeff() < -1e-9) return true;
      }
      return false;
    };
    for (const Part& p : obj.parts) {
      for (int axis = 0; axis < 3; ++axis) {
        const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
        const int nu = std::max(1, static_cast<int>(std::ceil(p.size_m[ua] / step)));
        const int nv = std::max(1, static_cast<int>(std::ceil(p.size_m[va] / step)));
        for (int side = 0; side < 2; ++side) {
          for (int i = 0; i <= nu; ++i) {
            for (int j = 0; j <= nv; ++j) {
              Eigen::Vector3d q = p.offset_m;
              q[axis] += (side == 0 ? -0.5 : 0.5) * p.size_m[axis];
              q[ua] += (static_cast<double>(i) / nu - 0.5) * p.size_m[ua];
              q[va] += (static_cast<double>(j) / nv - 0.5) * p.size_m[va];
              if (inside(q, &p)) continue;  // not exposed: another part of the obstacle covers it
              double best = std::numeric_limits<double>::infinity();
              for (const auto& s : pts) best = std::min(best, (s - q).squaredNorm());
              const double cell = std::hypot(p.size_m[ua] / nu, p.size_m[va] / nv);
              worst = std::max(worst, std::sqrt(best) + 0.5 * cell);
            }
          }
        }
      }
    }
  }
  return worst;
}

}  // namespace pav::trainer

// The world a scenario describes, compiled: the world's own copy of every obstacle's geometry, look and
// motion (nothing points back into the scenario), the seeded points the "points" sensor reports, and a grid
// over the static obstacles, so the queries of a tick (clearance, the points in range, what a camera can see)
// cost little more in a city of 10 000 buildings than in a street of 100.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "recordings/scenario/traffic_path.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {

/// A box of an obstacle's shape, relative to the obstacle's centre.
struct Part {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
};

/// How an obstacle moves: a traffic PAV's path of legs and turns, else a piecewise-linear path through its
/// waypoints, else a constant velocity from center_W at t = 0 (zero: it stands still).
struct MotionScript {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  std::vector<recordings::Waypoint>
      waypoints;      // t strictly increasing; held before the first and after the last
  bool loop = false;  // repeat the path with period t_last - t_first
  // Traffic: present only in [active_from, active_until); outside it parked at parked_W, still (far below the
  // ground, out of every sensor's range).
  double active_from_s = -std::numeric_limits<double>::infinity();
  double active_until_s = std::numeric_limits<double>::infinity();
  Eigen::Vector3d parked_W = Eigen::Vector3d::Zero();
  // A traffic PAV whose route turns (fly-by, fly-over): its path, an analytic function of time; null else.
  std::shared_ptr<const recordings::TrafficPath> path;
  bool moving() const { return path || !waypoints.empty() || !velocity_W.isZero(0.0); }
};

/// How an obstacle looks to the cameras.
struct Look {
  bool textured = true;  // false: a plain facade, what block matching cannot see
  double albedo = 0.75;  // grey level of its surfaces in [0, 1]
  Eigen::Vector2d texture_offset = Eigen::Vector2d::Zero();  // which patch of the procedural texture
};

/// A run of one of the world's lists: [first, first + count).
struct Span {
  std::size_t first = 0, count = 0;
};

/// An obstacle: its parts, look, motion and render label.
struct WorldObject {
  int id = 1;  // the scenario's obstacle id (what contacts and collisions name)
  std::vector<Part> parts;
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();  // the box the parts fill, centred on the obstacle
  Look look;
  MotionScript motion;
  std::uint16_t label = 1;      // in the object-id pass (trainer/render/gl/render.hpp)
  Span boxes;                   // its parts in World::boxes (static) or World::moving_boxes (moving)
  Span points;                  // its points in World::points_W (static) or World::moving_points (moving)
  double face_spacing_m = 0.0;  // > 0: a building; the points sensor samples its faces near the vehicle
  int prism = -1;  // >= 0: a building over a footprint polygon, World::prisms[prism] (no boxes, no parts)
  bool moving() const { return motion.moving(); }
};

/// A building over a footprint polygon: its outline (counter-clockwise), base and top.
struct Prism {
  std::vector<Eigen::Vector2d> footprint_W;
  double base_m = 0.0, top_m = 1.0;
};

/// The closed triangle mesh of a prism (walls two triangles an edge, roof and floor ear-clipped), for ODE.
vehicle::Mesh prismMesh(int id, const Prism& prism);

/// Appends to out the lattice points of a prism's walls and roof (and its floor when with_bottom) that face
/// p_W and lie within range_m of it: each wall divided along its edge and its height into cells of at most
/// spacing_m (their centres), the roof and floor on a world-fixed grid of spacing_m / 2 clipped to the
/// footprint (a cell outside it sampled at the nearest boundary point). Every spot of the prism's surface is
/// within spacing_m / sqrt 2 of a sample, as on a box's faces (appendFacePoints).
void appendPrismPoints(const Prism& prism, double spacing_m, bool with_bottom, const Eigen::Vector3d& p_W,
                       double range_m, std::vector<Eigen::Vector3d>& out);

/// A sampled point riding on a moving obstacle.
struct MovingPoint {
  std::size_t object = 0;                              // index into World::objects
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // from the obstacle's centre
};

/// A box of a moving obstacle, for ODE (a kinematic body) and the clearance.
struct MovingBox {
  std::size_t object = 0;                              // index into World::objects
  int id = 1;                                          // the obstacle's id
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // the part's centre from the obstacle's centre
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
};

/// An axis-aligned box in the world frame.
struct Aabb {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
  /// Euclidean distance from p_W (0 inside).
  double distance(const Eigen::Vector3d& p_W) const {
    return (min_W - p_W).cwiseMax(p_W - max_W).cwiseMax(0.0).norm();
  }
};

/// A uniform grid over the x-y footprints of boxes (each box listed in every cell its footprint overlaps).
/// A grid rather than a BVH: the worlds are cities, boxes of similar size spread over a plane, where a grid
/// answers both queries of a tick in a few cells, builds in one pass, and has no balance to get wrong.
class BoxGrid {
 public:
  BoxGrid() = default;
  /// Item i is boxes[i], named ids[i] in answers (ids ascending, or empty for 0, 1, ...). Cells about the
  /// size of a box's footprint, or of the mean area per box if that is larger.
  explicit BoxGrid(std::vector<Aabb> boxes, std::vector<std::uint32_t> ids = {});

  std::size_t size() const { return boxes_.size(); }
  int cellsX() const { return nx_; }
  int cellsY() const { return ny_; }

  /// The ids of the items whose box is within r_m of p_W (3-D distance), ascending, each once. out is reused.
  void within(const Eigen::Vector3d& p_W, double r_m, std::vector<std::uint32_t>& out) const;

  /// The least distance(id) over all items; distance(id) must be at least the distance from p_W to the item's
  /// box, so the search skips items and rings of cells that cannot beat the best so far. None without items.
  /// upto: only items that could beat it are asked (the answer is then at most upto, or none).
  template <class Distance>
  std::optional<double> nearest(const Eigen::Vector3d& p_W, Distance&& distance,
                                double bound = std::numeric_limits<double>::infinity()) const;

 private:
  int cellX(double x) const;
  int cellY(double y) const;

  std::vector<Aabb> boxes_;
  std::vector<std::uint32_t> ids_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // the footprints' lower corner
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  // nx * ny + 1 offsets into items_ (row y, then x)
  std::vector<std::uint32_t> items_;
};

/// Where the traffic PAVs can be, by time. The span from the first spawn to the last arrival is cut into
/// buckets of bucket_s; each bucket is a BoxGrid over the boxes the PAVs active in it sweep during it (the
/// box of their parts along their path). A query at t answers from t's bucket, a superset of the PAVs whose
/// parts come within r of p at any time in it, so what a tick costs follows the PAVs near the vehicle, not
/// all of them. Built once with the world; nothing in it depends on the vehicle.
class TrafficIndex {
 public:
  TrafficIndex() = default;
  /// objects[traffic.first, traffic.first + traffic.count): the PAVs (waypoint paths, finite active spans).
  TrafficIndex(const std::vector<WorldObject>& objects, Span traffic, double bucket_s = 1.0);
  /// The moving objects of `members` (any motion: a path, waypoints, a constant velocity) over [from_s,
  /// until_s) only: a query at another time finds none (the caller looks at every member then). Each
  /// swept box holds the object's size box as well as its parts (its sampled points lie in the size box).
  TrafficIndex(const std::vector<WorldObject>& objects, const std::vector<std::uint32_t>& members,
               double from_s, double until_s, double bucket_s = 1.0);

  bool empty() const { return buckets_.empty(); }
  /// The fastest leg of any PAV (m/s).
  double maxSpeed() const { return max_speed_; }
  /// t's bucket, or -1 when no PAV is active then.
  std::int64_t bucket(double t_s) const;
  /// The PAVs (indices into World::objects) active during t's bucket whose swept box is within r_m of p_W,
  /// ascending, each once. out is reused.
  void within(double t_s, const Eigen::Vector3d& p_W, double r_m, std::vector<std::uint32_t>& out) const;
  /// The least distance(object) over the PAVs of t's bucket that could beat bound (distance(object) at least
  /// the distance from p_W to the object's parts); bound when none does.
  template <class Distance>
  double nearest(double t_s, const Eigen::Vector3d& p_W, Distance&& distance, double bound) const {
    const std::int64_t b = bucket(t_s);
    if (b < 0) return bound;
    const auto best = buckets_[static_cast<std::size_t>(b)].nearest(p_W, distance, bound);
    return best ? std::min(*best, bound) : bound;
  }

 private:
  double t0_s_ = 0.0, bucket_s_ = 1.0;
  std::vector<BoxGrid> buckets_;
  double max_speed_ = 0.0;
  void build(const std::vector<WorldObject>& objects, const std::vector<std::uint32_t>& members,
             double from_s, double until_s, double bucket_s, bool with_size);
};

struct World {
  std::vector<WorldObject> objects;        // every obstacle, in the scenario's order
  std::vector<vehicle::Box> boxes;         // static obstacles' parts, for ODE and the clearance
  std::vector<Prism> prisms;               // buildings over footprint polygons (WorldObject::prism)
  std::vector<vehicle::Mesh> meshes;       // their meshes for ODE, in the same order
  std::vector<MovingBox> moving_boxes;     // moving obstacles' parts
  std::vector<Eigen::Vector3d> points_W;   // the "points" sensor's cloud of static obstacles, world frame
  std::vector<MovingPoint> moving_points;  // the "points" sensor's points on moving obstacles
  BoxGrid grid;                 // over the static objects' boxes (parts and points), by index into objects
  std::size_t n_buildings = 0;  // the city's buildings: the objects after the scenario's obstacles
  Span traffic;                 // the traffic PAVs: objects [first, first + count), after the buildings
  double face_range_m = 0.0;    // the points sensor samples building faces within this range (city.points)
  TrafficIndex traffic_index;   // where the traffic PAVs can be, by time
  // The scenario's moving obstacles (objects below nObstacles(), ascending), and where they can be during the
  // scenario's duration (bucket -1: another time, look at each of them).
  std::vector<std::uint32_t> moving_obstacles;
  TrafficIndex obstacle_index;
  /// The scenario's own obstacles: objects [0, nObstacles()), before the buildings.
  std::size_t nObstacles() const { return objects.size() - n_buildings - traffic.count; }
  /// Whether object k is a traffic PAV.
  bool isTraffic(std::size_t k) const { return k >= traffic.first && k < traffic.first + traffic.count; }
};

/// Where an obstacle is and how fast it moves at a time.
struct ObjectPose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // its centre
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
};

/// Where a motion script puts its obstacle at time t: on its waypoints (velocity zero while held at either
/// end, unless it loops), or along its constant velocity.
ObjectPose poseAt(const MotionScript& motion, double t_s);
/// The one motion lookup of the world: object (an index into world.objects) at time t.
inline ObjectPose poseAt(const World& world, std::size_t object, double t_s) {
  return poseAt(world.objects[object].motion, t_s);
}

/// The boxes of a shape filling size (a box is itself; a figure is head, torso, arms and legs).
std::vector<Part> shapeParts(recordings::ObstacleSpec::Shape shape, const Eigen::Vector3d& size_m);

/// Builds the world; the same scenario (and seed) gives the same points. The world keeps nothing of the
/// scenario. The city's buildings follow the obstacles (static boxes, textured, no sampled points: the
/// points sensor samples their faces). Throws recordings::ConfigError past 65534 objects (the labels are 16
/// bit).
World buildWorld(const recordings::Scenario& scenario);

/// The coverage radius of the sampled obstacles' points [m]: the largest distance from a spot of a sampled
/// obstacle's exposed surface (its parts' faces, on a grid, plus the grid's half-diagonal) to the nearest of
/// its own points; 0 without sampled obstacles. Random samples (the paper's cube, obstacles[].points) have
/// holes no lattice bound gives: the safety filter keeps at least this from them (docs/field.md, A1).
double sampledCoverage_m(const World& world);

/// The moving obstacles' parts where they are at time t (in the order of World::moving_boxes).
std::vector<vehicle::Box> movingBoxesAt(const World& world, double t_s);

/// Distance from p_W to the nearest obstacle surface at time t (0 inside), the moving obstacles where their
/// script puts them then; none without obstacles. What the sessions record as clearance. Exact: the static
/// obstacles through the grid, the moving ones one by one.
std::optional<double> distanceToObstacles(const World& world, double t_s, const Eigen::Vector3d& p_W);

/// Distance from p_W to the nearest box surface (0 inside); none without boxes. Every box: the oracle.
std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W);

template <class Distance>
std::optional<double> BoxGrid::nearest(const Eigen::Vector3d& p_W, Distance&& distance, double upto) const {
  if (boxes_.empty()) return std::nullopt;
  // A lower bound is skipped only when it beats the best by more than rounding: the bound and the item's own
  // distance are computed by different formulas, and the minimum must be the one the oracle finds.
  const auto beats = [](double bound, double best) { return bound > best + 1e-12 * (1.0 + best); };
  // p projected onto the grid's rectangle; a cell r rings out from q's is at least (r - 1) cells from q, and
  // (q the projection onto a convex set) |p - y|^2 >= |p - q|^2 + |q - y|^2 for every y inside.
  const double x_hi = origin_.x() + nx_ * cell_m_, y_hi = origin_.y() + ny_ * cell_m_;
  const double qx = std::clamp(p_W.x(), origin_.x(), x_hi), qy = std::clamp(p_W.y(), origin_.y(), y_hi);
  const double out2 = (p_W.x() - qx) * (p_W.x() - qx) + (p_W.y() - qy) * (p_W.y() - qy);
  const int ix = cellX(qx), iy = cellY(qy);
  double best = upto;
  const auto visit = [&](int x, int y) {
    const std::size_t c =
        static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t i = items_[k];
      if (beats(boxes_[i].distance(p_W), best)) continue;
      best = std::min(best, static_cast<double>(distance(ids_[i])));
    }
  };
  const int rings = std::max(nx_, ny_);
  for (int r = 0; r <= rings; ++r) {
    if (r > 0) {
      const double gap = (r - 1) * cell_m_;
      if (beats(std::sqrt(out2 + gap * gap), best)) break;
    }
    const int x0 = ix - r, x1 = ix + r, y0 = iy - r, y1 = iy + r;
    for (int y = std::max(y0, 0); y <= std::min(y1, ny_ - 1); ++y) {
      if (y == y0 || y == y1) {
        for (int x = std::max(x0, 0); x <= std::min(x1, nx_ - 1); ++x) visit(x, y);
      } else {
        if (x0 >= 0) visit(x0, y);
        if (x1 < nx_ && x1 != x0) visit(x1, y);
      }
    }
  }
  return best;
}

}  // namespace pav::trainer

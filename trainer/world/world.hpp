// The world a scenario describes: obstacle geometry for ODE and the seeded
// points the "points" sensor reports.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "recordings/scenario.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {

/// A box of an obstacle's shape, relative to the obstacle's centre.
struct Part {
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
};

/// An obstacle as the cameras see it: its parts, look and motion.
struct WorldObject {
  const recordings::ObstacleSpec* spec = nullptr;  // into the scenario the world was built from
  std::vector<Part> parts;
  std::uint8_t label = 1;  // in the object-id pass (trainer/render.hpp)
  Eigen::Vector2d texture_offset = Eigen::Vector2d::Zero();
};

/// A sampled point riding on a moving obstacle.
struct MovingPoint {
  std::size_t object = 0;  // index into World::objects
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
};

/// A box of a moving obstacle, for ODE (a kinematic body) and the clearance.
struct MovingBox {
  std::size_t object = 0;  // index into World::objects
  vehicle::Box box;        // centre_W = the part's offset from the obstacle's centre
};

struct World {
  std::vector<vehicle::Box> boxes;        // static obstacles' parts, for ODE and the clearance
  std::vector<MovingBox> moving_boxes;    // moving obstacles' parts
  std::vector<Eigen::Vector3d> points_W;  // the "points" sensor's cloud of static obstacles, world frame
  std::vector<WorldObject> objects;       // every obstacle, for rendering
  std::vector<MovingPoint> moving_points;  // the "points" sensor's points on moving obstacles
};

/// Centre and velocity of an obstacle at time t (its waypoints, or its constant velocity).
Eigen::Vector3d centerAt(const recordings::ObstacleSpec& obstacle, double t_s);
Eigen::Vector3d velocityAt(const recordings::ObstacleSpec& obstacle, double t_s);

/// The boxes of a shape filling size (a box is itself; a figure is head, torso, arms and legs).
std::vector<Part> shapeParts(recordings::ObstacleSpec::Shape shape, const Eigen::Vector3d& size_m);

/// Builds the world; the same scenario (and seed) gives the same points. The world points into the scenario,
/// which must outlive it.
World buildWorld(const recordings::Scenario& scenario);

/// The moving obstacles' parts where they are at time t (in the order of World::moving_boxes).
std::vector<vehicle::Box> movingBoxesAt(const World& world, double t_s);

/// Distance from p_W to the nearest obstacle surface at time t (0 inside), the moving obstacles where their
/// script puts them then; none without obstacles. What the sessions record as clearance.
std::optional<double> distanceToObstacles(const World& world, double t_s, const Eigen::Vector3d& p_W);

/// Distance from p_W to the nearest box surface (0 inside); none without boxes.
std::optional<double> distanceToBoxes(const std::vector<vehicle::Box>& boxes, const Eigen::Vector3d& p_W);

}  // namespace pav::trainer

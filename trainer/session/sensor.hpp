// The sensor interface: what the field sees. Each sensor keeps its own rate
// and latency; the loop asks at every control tick for the newest cloud.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/world.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {

/// The newest cloud, body frame B (FLU), relative to the vehicle.
struct SensorReading {
  std::span<const Eigen::Vector3f> points_B;
  std::span<const Eigen::Vector3f> velocities_B;  // per point v_WP_B; empty: a static world
  bool valid = true;   // false: no usable data (stale, dropped); the loop gives no correction and records it
  double age_s = 0.0;  // time since the cloud was captured
  bool fault = false;  // with valid false: the newest capture failed (bad images, a matcher error)
};

class Sensor {
 public:
  virtual ~Sensor() = default;
  /// Called every control tick with the true state. Never throws.
  virtual SensorReading read(std::int64_t tick, double t_s, const vehicle::VehicleState& state) = 0;
  /// "points", "stereo", "depth": the session header's sensor.
  virtual std::string name() const = 0;
};

/// The scenario's sampled obstacle points, exact and fresh every tick (no occlusion): the static ones within
/// range_m of the vehicle (found through the world's grid, in the world's order), the lattice on the
/// buildings' faces that face the vehicle within the city's point range, and the points on moving obstacles
/// within range_m, with their velocity (the traffic PAVs found through the world's traffic index).
/// The points sensor sees only the points sampled on obstacles: throws ConfigError naming the file and
/// obstacles[k].points when the scenario's sensor is "points", the assist is on and an obstacle has none (it
/// would be flown into unseen). makeSensor calls it too.
void requireVisibleObstacles(const recordings::Scenario& scenario, const std::string& file);

class PointsSensor : public Sensor {
 public:
  /// range_m: the scenario's sensor.far_m (200 m unless it says otherwise).
  explicit PointsSensor(const World& world, double range_m = recordings::SensorSpec{}.far_m);
  SensorReading read(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  std::string name() const override { return "points"; }

 private:
  // The steps of read(), in the cloud's order: the sampled static points in range, the buildings' face
  // lattice, the moving points with their velocities.
  void addStaticPoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB);
  void addFacePoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB);
  void addMovingPoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB, double t_s);

  const World& world_;
  double range_m_, margin_m_;
  // The static objects within range + margin of where the vehicle was when the grid was last asked: every
  // object in range while the vehicle stays within the margin of there (each point is then tested itself).
  std::vector<std::uint32_t> near_;
  Eigen::Vector3d asked_at_W_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Vector3f> cloud_B_, velocities_B_;
  std::vector<Eigen::Vector3d> faces_W_;       // building face points of this read, world frame
  std::vector<std::size_t> moving_obstacles_;  // the scenario's moving obstacles with points (not traffic)
  std::vector<std::uint32_t> traffic_;         // the PAVs the index puts within range this read
  std::vector<std::size_t> movers_;            // the moving objects looked at this read, ascending
};

}  // namespace pav::trainer

// The sensor interface: what the field sees. Each sensor keeps its own rate
// and latency; the loop asks at every control tick for the newest cloud.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "recordings/scenario.hpp"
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

/// The scenario's sampled obstacle points, exact and fresh every tick (no occlusion). Points on moving
/// obstacles come with their velocities.
class PointsSensor : public Sensor {
 public:
  explicit PointsSensor(const World& world)
      : world_(world), points_W_(world.points_W), cloud_B_(world.points_W.size() + world.moving_points.size()) {}
  SensorReading read(std::int64_t tick, double t_s, const vehicle::VehicleState& state) override;
  std::string name() const override { return "points"; }

 private:
  const World& world_;
  const std::vector<Eigen::Vector3d>& points_W_;
  std::vector<Eigen::Vector3f> cloud_B_, velocities_B_;
};

}  // namespace pav::trainer

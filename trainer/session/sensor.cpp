#include "trainer/session/sensor.hpp"

#include <Eigen/Geometry>

#include "recordings/config_error.hpp"

namespace pav::trainer {

SensorReading PointsSensor::read(std::int64_t, double t_s, const vehicle::VehicleState& s) {
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  for (std::size_t i = 0; i < points_W_.size(); ++i) cloud_B_[i] = (R_BW * (points_W_[i] - s.p_WB)).cast<float>();
  if (world_.moving_points.empty()) return {cloud_B_, {}, true, 0.0};
  // Moving obstacles: static points stand still, the others ride on their obstacle.
  velocities_B_.assign(cloud_B_.size(), Eigen::Vector3f::Zero());
  const std::size_t n_static = points_W_.size();
  for (std::size_t i = 0; i < world_.moving_points.size(); ++i) {
    const MovingPoint& m = world_.moving_points[i];
    const auto& spec = *world_.objects[m.object].spec;
    cloud_B_[n_static + i] = (R_BW * (centerAt(spec, t_s) + m.offset_m - s.p_WB)).cast<float>();
    velocities_B_[n_static + i] = (R_BW * velocityAt(spec, t_s)).cast<float>();
  }
  return {cloud_B_, velocities_B_, true, 0.0};
}

}  // namespace pav::trainer

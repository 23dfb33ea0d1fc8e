#include "trainer/sensor.hpp"

#include <Eigen/Geometry>

namespace pav::trainer {

SensorReading PointsSensor::read(std::int64_t, double, const vehicle::VehicleState& s) {
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  for (std::size_t i = 0; i < points_W_.size(); ++i) cloud_B_[i] = (R_BW * (points_W_[i] - s.p_WB)).cast<float>();
  return {cloud_B_, {}, true, 0.0};
}

}  // namespace pav::trainer

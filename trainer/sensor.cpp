#include "trainer/sensor.hpp"

#include <Eigen/Geometry>

#include "recordings/config_error.hpp"

namespace pav::trainer {

SensorReading PointsSensor::read(std::int64_t, double, const vehicle::VehicleState& s) {
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  for (std::size_t i = 0; i < points_W_.size(); ++i) cloud_B_[i] = (R_BW * (points_W_[i] - s.p_WB)).cast<float>();
  return {cloud_B_, {}, true, 0.0};
}

std::unique_ptr<Sensor> makeSensor(const std::string& type, const recordings::Scenario&, const World& world) {
  if (type == "points") return std::make_unique<PointsSensor>(world);
  throw recordings::ConfigError("(sensor)", "sensor", type, "unknown sensor (known: points)");
}

}  // namespace pav::trainer

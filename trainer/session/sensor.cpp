#include "trainer/session/sensor.hpp"

#include <Eigen/Geometry>
#include <string>

#include "recordings/scenario/config_error.hpp"
#include "trainer/world/city.hpp"

namespace pav::trainer {

void requireVisibleObstacles(const recordings::Scenario& sc, const std::string& file) {
  // Without the assist nothing acts on the cloud: an unseen obstacle misleads no one.
  if (sc.sensor.type != recordings::SensorSpec::Type::kPoints || !sc.assist) return;
  for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
    if (sc.obstacles[k].n_points > 0) continue;
    throw recordings::ConfigError(
        file.empty() ? "(scenario)" : file, "obstacles[" + std::to_string(k) + "].points", "0",
        "the points sensor sees only sampled points, so this obstacle would be invisible: "
        "give it points, or fly it with --sensor stereo or depth");
  }
}

PointsSensor::PointsSensor(const World& world, double range_m)
    : world_(world), range_m_(range_m), margin_m_(std::max(1.0, 0.05 * range_m)) {
  for (std::size_t k = 0; k < world.nObstacles(); ++k) {
    if (world.objects[k].moving() && world.objects[k].points.count > 0) moving_obstacles_.push_back(k);
  }
}

SensorReading PointsSensor::read(std::int64_t, double t_s, const vehicle::VehicleState& s) {
  const Eigen::Matrix3d R_BW = s.q_WB.toRotationMatrix().transpose();
  cloud_B_.clear();
  // Static points: only those of the objects the grid finds in range, then each point's own distance; objects
  // and their points keep the world's order, so a world wholly in range gives the cloud it always gave.
  if (!((s.p_WB - asked_at_W_).norm() <= 0.99 * margin_m_)) {  // 1 % against rounding; NaN: never asked
    const double faces = world_.n_buildings > 0 ? world_.face_range_m : 0.0;
    world_.grid.within(s.p_WB, std::max(range_m_, faces) + margin_m_, near_);
    asked_at_W_ = s.p_WB;
  }
  addStaticPoints(R_BW, s.p_WB);
  // Buildings: the lattice on their faces within the city's point range (after the sampled obstacles: the
  // buildings follow them in the world's order).
  if (world_.n_buildings > 0) addFacePoints(R_BW, s.p_WB);
  if (world_.moving_points.empty()) return {cloud_B_, {}, true, 0.0};
  addMovingPoints(R_BW, s.p_WB, t_s);
  return {cloud_B_, velocities_B_, true, 0.0};
}

void PointsSensor::addStaticPoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB) {
  const double r2 = range_m_ * range_m_;
  std::size_t most = world_.moving_points.size();
  for (const std::uint32_t k : near_) most += world_.objects[k].points.count;
  cloud_B_.resize(most);
  std::size_t n = 0;
  for (const std::uint32_t k : near_) {
    const WorldObject& obj = world_.objects[k];
    const Eigen::Vector3d* p_W = world_.points_W.data() + obj.points.first;
    // Its points lie in its box (sampled as centre + u half, |u| <= 1, and rounding keeps order), so the
    // box's nearest and farthest corners decide for all of them when they are on one side of the range: the
    // same answer, in floating point too, as each point's own test.
    const Eigen::Vector3d half = 0.5 * obj.size_m, lo = obj.motion.center_W - half,
                          hi = obj.motion.center_W + half;
    const Eigen::Vector3d to_lo = lo - p_WB, to_hi = hi - p_WB;
    const double far2 = to_lo.cwiseAbs().cwiseMax(to_hi.cwiseAbs()).squaredNorm();
    const double near2 = to_lo.cwiseMax(-to_hi).cwiseMax(0.0).squaredNorm();
    if (near2 > r2) continue;
    if (far2 <= r2) {
      for (std::size_t i = 0; i < obj.points.count; ++i)
        cloud_B_[n++] = (R_BW * (p_W[i] - p_WB)).cast<float>();
      continue;
    }
    for (std::size_t i = 0; i < obj.points.count; ++i) {
      const Eigen::Vector3d d = p_W[i] - p_WB;
      if (d.squaredNorm() <= r2) cloud_B_[n++] = (R_BW * d).cast<float>();
    }
  }
  cloud_B_.resize(n);
}

void PointsSensor::addFacePoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB) {
  faces_W_.clear();
  for (const std::uint32_t k : near_) {
    const WorldObject& obj = world_.objects[k];
    if (obj.face_spacing_m <= 0.0) continue;
    if (obj.prism >= 0) {  // over a footprint polygon: its walls, roof (and floor when raised)
      const Prism& pr = world_.prisms[static_cast<std::size_t>(obj.prism)];
      appendPrismPoints(pr, obj.face_spacing_m, pr.base_m > 0.0, p_WB, world_.face_range_m, faces_W_);
      continue;
    }
    const Eigen::Vector3d half = 0.5 * obj.size_m;
    const Eigen::Vector3d lo = obj.motion.center_W - half, hi = obj.motion.center_W + half;
    appendFacePoints(lo, hi, obj.face_spacing_m, lo.z() > 0.0, p_WB, world_.face_range_m, faces_W_);
  }
  for (const auto& p_W : faces_W_) cloud_B_.push_back((R_BW * (p_W - p_WB)).cast<float>());
}

void PointsSensor::addMovingPoints(const Eigen::Matrix3d& R_BW, const Eigen::Vector3d& p_WB, double t_s) {
  // Moving obstacles: static points stand still, the others ride on their obstacle. The scenario's own moving
  // obstacles and the traffic PAVs are looked at only when their index puts them within range (the former
  // all of them past the scenario's duration); of each, the points within range (like the static ones), in
  // the world's order.
  const double r2 = range_m_ * range_m_;
  const std::size_t n_static = cloud_B_.size();
  velocities_B_.assign(n_static, Eigen::Vector3f::Zero());
  if (world_.obstacle_index.bucket(t_s) >= 0) {
    world_.obstacle_index.within(t_s, p_WB, range_m_ + 1.0, traffic_);
    movers_.assign(traffic_.begin(), traffic_.end());
  } else {
    movers_.assign(moving_obstacles_.begin(), moving_obstacles_.end());
  }
  if (!world_.traffic_index.empty()) {
    world_.traffic_index.within(t_s, p_WB, range_m_ + 1.0, traffic_);
    movers_.insert(movers_.end(), traffic_.begin(), traffic_.end());
  }
  for (const std::size_t k : movers_) {
    const WorldObject& obj = world_.objects[k];
    const MotionScript& ms = obj.motion;
    // A traffic PAV before its spawn or after its route is parked out of the world.
    if (world_.isTraffic(k) && (t_s < ms.active_from_s || t_s >= ms.active_until_s)) continue;
    const ObjectPose pose = poseAt(world_, k, t_s);
    const Eigen::Vector3f v_B = (R_BW * pose.v_W).cast<float>();
    const MovingPoint* m = world_.moving_points.data() + obj.points.first;
    for (std::size_t i = 0; i < obj.points.count; ++i) {
      const Eigen::Vector3d d = pose.p_W + m[i].offset_m - p_WB;
      if (!(d.squaredNorm() <= r2)) continue;
      cloud_B_.push_back((R_BW * d).cast<float>());
      velocities_B_.push_back(v_B);
    }
  }
}

}  // namespace pav::trainer

#include "trainer/session/plant.hpp"

#include <algorithm>
#include <cmath>

namespace pav::trainer {

vehicle::VehicleState initialState(const recordings::Scenario& sc) {
  vehicle::VehicleState s;
  s.p_WB = sc.initial_position_W;
  s.v_WB_W = sc.initial_velocity_W;
  s.rotor_thrust_n.fill(sc.vehicle.mass_kg * sc.vehicle.gravity_mps2 / 4.0);  // start in hover
  return s;
}

namespace {
// How far the vehicle may move before the PAVs near it are asked for again.
constexpr double kNearMarginM = 5.0;
}  // namespace

OdePlant::OdePlant(const recordings::Scenario& sc, const World& world)
    : world_(world),
      sim_(sc.vehicle, world.boxes, initialState(sc), 1.0 / sc.physics_hz, movingBoxesAt(world, 0.0),
           world.meshes) {
  if (sc.wind.enabled()) wind_.emplace(sc.wind, sc.seed, 1.0 / sc.physics_hz);
  // The vehicle's sphere touches a box only if their AABBs meet, within sqrt(3) radii of its centre.
  reach_m_ = std::sqrt(3.0) * sc.vehicle.arm_radius_m + 0.1;
  for (std::size_t k = world.traffic.first; k < world.traffic.first + world.traffic.count; ++k)
    traffic_objects_.push_back(static_cast<std::uint32_t>(k));
  // Every body starts in the simulation; the first step parks the obstacles and PAVs far from the vehicle.
  for (std::size_t b = 0; b < world.moving_boxes.size(); ++b) awake_.push_back(b);
}

void OdePlant::nearBoxes(const TrafficIndex& index, Near& near, bool all,
                         const std::vector<std::uint32_t>& every, double t_s) {
  const Eigen::Vector3d& p = sim_.state().p_WB;
  const auto add = [&](std::uint32_t k) {
    const Span& boxes = world_.objects[k].boxes;
    for (std::size_t b = boxes.first; b < boxes.first + boxes.count; ++b) next_.push_back(b);
  };
  if (all || !p.allFinite()) {  // a lost vehicle: every one, as before the index
    for (const std::uint32_t k : every) add(k);
    return;
  }
  const std::int64_t bucket = index.bucket(t_s);
  if (bucket != near.bucket || !((p - near.at_W).norm() <= kNearMarginM)) {
    index.within(t_s, p, reach_m_ + kNearMarginM, near.objects);
    near.bucket = bucket;
    near.at_W = p;
  }
  for (const std::uint32_t k : near.objects) add(k);
}

void OdePlant::reset(const vehicle::VehicleState& state) {
  sim_.reset(state);
  contact_ids_.clear();
  contacts_.clear();
}

void OdePlant::step(const vehicle::Command& total, double t_s) {
  // Moving obstacles where their script puts them now, moving on over the step, each only while its index
  // puts it within reach: the scenario's own obstacles (all of them past its duration), then the traffic
  // PAVs. The others are parked: no body, not collided; none of them could have touched the vehicle, so the
  // step is the same bit for bit.
  next_.clear();
  nearBoxes(world_.obstacle_index, near_obstacles_, world_.obstacle_index.bucket(t_s) < 0,
            world_.moving_obstacles, t_s);
  nearBoxes(world_.traffic_index, near_traffic_, false, traffic_objects_, t_s);
  // Park those that left, then move those near in ascending order (a box moved back in comes first in the
  // moving space's list; the others keep the order the last step left).
  std::size_t n = 0;
  for (const std::size_t b : awake_) {
    while (n < next_.size() && next_[n] < b) ++n;
    if (n == next_.size() || next_[n] != b) sim_.parkObstacle(b);
  }
  for (const std::size_t b : next_) {
    const MovingBox& m = world_.moving_boxes[b];
    const ObjectPose pose = poseAt(world_, m.object, t_s);
    sim_.moveObstacle(b, pose.p_W + m.offset_m, pose.v_W);
  }
  awake_.swap(next_);
  if (wind_) sim_.setWind(wind_->step());
  sim_.step(total);
  contact_ids_.clear();
  contacts_.clear();
  for (const auto& c : sim_.contacts()) {
    const auto at = std::find(contact_ids_.begin(), contact_ids_.end(), c.obstacle_id);
    if (at == contact_ids_.end()) {
      contact_ids_.push_back(c.obstacle_id);
      contacts_.push_back({c.obstacle_id, c.p_W, c.n_W, c.closing_speed_mps});
    } else if (auto& kept = contacts_[static_cast<std::size_t>(at - contact_ids_.begin())];
               c.closing_speed_mps > kept.closing_speed_mps) {
      // Several points on one obstacle (a box edge, the sphere between two faces): the hardest hit counts.
      kept = {c.obstacle_id, c.p_W, c.n_W, c.closing_speed_mps};
    }
  }
}

TripodPlant::TripodPlant(const recordings::Scenario& sc) {
  state_.p_WB = sc.initial_position_W;
}

}  // namespace pav::trainer

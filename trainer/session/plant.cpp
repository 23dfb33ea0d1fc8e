#include "trainer/session/plant.hpp"

#include <algorithm>

namespace pav::trainer {

vehicle::VehicleState initialState(const recordings::Scenario& sc) {
  vehicle::VehicleState s;
  s.p_WB = sc.initial_position_W;
  s.v_WB_W = sc.initial_velocity_W;
  s.rotor_thrust_n.fill(sc.vehicle.mass_kg * sc.vehicle.gravity_mps2 / 4.0);  // start in hover
  return s;
}

OdePlant::OdePlant(const recordings::Scenario& sc, const World& world)
    : world_(world),
      sim_(sc.vehicle, world.boxes, initialState(sc), 1.0 / sc.physics_hz, movingBoxesAt(world, 0.0)) {
  if (sc.wind.enabled()) wind_.emplace(sc.wind, sc.seed, 1.0 / sc.physics_hz);
}

void OdePlant::reset(const vehicle::VehicleState& state) {
  sim_.reset(state);
  contact_ids_.clear();
  contacts_.clear();
}

void OdePlant::step(const vehicle::Command& total, double t_s) {
  // Moving obstacles where their script puts them now, moving on over the step.
  for (std::size_t i = 0; i < world_.moving_boxes.size(); ++i) {
    const MovingBox& m = world_.moving_boxes[i];
    const ObjectPose pose = poseAt(world_, m.object, t_s);
    sim_.moveObstacle(i, pose.p_W + m.offset_m, pose.v_W);
  }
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

// What the runner's physics phase advances: the ODE quadrotor of `fly`, or the tripod of the paper's Section
// VI experiments (a sensor held still, nothing flies).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "recordings/scenario/scenario.hpp"
#include "trainer/world/wind.hpp"
#include "trainer/world/world.hpp"
#include "vehicle/command.hpp"
#include "vehicle/vehicle.hpp"

namespace pav::trainer {

/// One obstacle (or the ground) in contact after a step: where, and how fast the vehicle closed on it.
struct PlantContact {
  int obstacle_id = vehicle::Contact::kGroundId;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // contact point
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // normal, obstacle toward vehicle
  double closing_speed_mps = 0.0;                  // vehicle::Contact::closing_speed_mps, before contact
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// The true state now.
  virtual const vehicle::VehicleState& state() const = 0;
  /// One physics step from t_s holding the command; moving obstacles where their script puts them at t_s.
  virtual void step(const vehicle::Command& total, double t_s) = 0;
  /// Obstacle ids in contact after the last step, each once, in the order found (Contact::kGroundId: ground).
  virtual const std::vector<int>& contactIds() const = 0;
  /// The same contacts, one per id in the same order: the point that closed fastest on that obstacle.
  virtual const std::vector<PlantContact>& contacts() const = 0;
  /// Puts the vehicle back in `state` (the live view's reset; a tripod ignores it).
  virtual void reset(const vehicle::VehicleState& state) { (void)state; }
  /// The wind (mean + gust, world frame, m/s) the next step will apply; none in a scenario without wind.
  virtual std::optional<Eigen::Vector3d> windNow() const { return std::nullopt; }
};

/// The scenario's initial state: its position and velocity, level, the rotors at hover thrust.
vehicle::VehicleState initialState(const recordings::Scenario& scenario);

/// The ODE vehicle among the world's static and moving obstacles, in the scenario's wind.
class OdePlant final : public Plant {
 public:
  /// The world must outlive the plant.
  OdePlant(const recordings::Scenario& scenario, const World& world);
  const vehicle::VehicleState& state() const override { return sim_.state(); }
  void step(const vehicle::Command& total, double t_s) override;
  const std::vector<int>& contactIds() const override { return contact_ids_; }
  const std::vector<PlantContact>& contacts() const override { return contacts_; }
  void reset(const vehicle::VehicleState& state) override;
  std::optional<Eigen::Vector3d> windNow() const override {
    return wind_ ? std::optional<Eigen::Vector3d>(wind_->now()) : std::nullopt;
  }

 private:
  const World& world_;
  vehicle::Simulation sim_;
  std::vector<int> contact_ids_;
  std::optional<WindModel> wind_;  // none: still air (the paper's scenarios)
  std::vector<PlantContact> contacts_;
  // Only the moving obstacles and PAVs the world's indexes put near the vehicle are in the simulation; the
  // rest parked.
  struct Near {
    std::vector<std::uint32_t> objects;  // within reach + margin of at_W in bucket
    Eigen::Vector3d at_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    std::int64_t bucket = -2;
  };
  // Appends to next_ the boxes of the objects index puts near the vehicle at t (of every one when all).
  void nearBoxes(const TrafficIndex& index, Near& near, bool all, const std::vector<std::uint32_t>& every,
                 double t_s);
  double reach_m_ = 0.0;  // an obstacle farther than this from the vehicle's centre cannot touch it
  Near near_obstacles_, near_traffic_;
  std::vector<std::uint32_t> traffic_objects_;
  std::vector<std::size_t> awake_, next_;  // moving boxes in the simulation (ascending)
};

/// A sensor on a tripod: level, still, heading +x at the scenario's initial position; steps change nothing.
class TripodPlant final : public Plant {
 public:
  explicit TripodPlant(const recordings::Scenario& scenario);
  const vehicle::VehicleState& state() const override { return state_; }
  void step(const vehicle::Command&, double) override {}
  const std::vector<int>& contactIds() const override { return none_; }
  const std::vector<PlantContact>& contacts() const override { return no_contacts_; }

 private:
  vehicle::VehicleState state_;
  std::vector<int> none_;
  std::vector<PlantContact> no_contacts_;
};

}  // namespace pav::trainer

// The simulated quadrotor: a constant model, a mutable ODE-backed world.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "command.hpp"

namespace pav::vehicle {

/// Attitude (PD on roll/pitch error, P on yaw rate) gains, per axis.
struct AttitudeGains {
  double kp_tilt_nm_per_rad = 11.8;   // I * wn^2, wn = 12 rad/s
  double kd_tilt_nms_per_rad = 1.77;  // 2 zeta wn I, zeta = 0.9
  double kp_yaw_rate_nms_per_rad = 0.6;
};

/// Everything constant about the vehicle. Defaults: the paper's simulation values.
struct VehicleModel {
  double mass_kg = 4.0;
  Eigen::Vector3d inertia_kgm2{0.082, 0.082, 0.149};  // diagonal, body FLU
  double arm_radius_m = 0.165;                        // rotor arm, also the collision sphere
  double gravity_mps2 = 9.80665;
  double drag_linear_nspm = 0.25;  // F = -c1 v - c2 |v| v, world frame
  double drag_quadratic_ns2pm2 = 0.08;
  double rotor_time_constant_s = 0.02;     // first-order lag of each rotor's thrust
  double yaw_moment_per_thrust_m = 0.016;  // rotor drag torque / thrust
  CommandLimits limits;
  AttitudeGains gains;
};

/// An axis-aligned box obstacle in the world (buildings, the paper's cube).
struct Box {
  int id = 0;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();
};

/// A static obstacle as a closed triangle mesh, world frame (a building over a footprint polygon: ODE
/// collides the vehicle's sphere with it as a trimesh, concave corners included).
struct Mesh {
  int id = 0;
  std::vector<Eigen::Vector3d> vertices_W;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

/// The mutable state of the vehicle.
struct VehicleState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();
  std::array<double, 4> rotor_thrust_n{0.0, 0.0, 0.0, 0.0};
};

/// A contact of the vehicle with the ground (obstacle_id = kGroundId) or a box.
struct Contact {
  static constexpr int kGroundId = -1;
  int obstacle_id = kGroundId;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double depth_m = 0.0;
  Eigen::Vector3d n_W =
      Eigen::Vector3d::UnitZ();  // unit contact normal, from the obstacle toward the vehicle
  // Closing speed along the normal before the step's contact forces act: -(v_vehicle - v_obstacle) . n_W,
  // both velocities at the start of the step (a moving obstacle's own velocity; 0 for static ones and the
  // ground). Positive: approaching. The impact speed of a contact that begins in this step.
  double closing_speed_mps = 0.0;
};

/// Roll, pitch, yaw (Z-Y-X Euler angles of R_WB) in radians.
Eigen::Vector3d eulerRpy(const Eigen::Quaterniond& q_WB);
/// The quaternion of the given Z-Y-X Euler angles.
Eigen::Quaterniond fromEulerRpy(double roll, double pitch, double yaw);

/// One RAII owner of an ODE world holding the vehicle, the ground and boxes.
/// Fixed step, no clock: step() advances exactly dt_s. Not copyable.
class Simulation {
 public:
  /// obstacles never move; moving ones (walking figures, vehicles) are kinematic bodies the caller places
  /// with moveObstacle() before each step: they push the vehicle and are not pushed back.
  /// meshes: static obstacles that are no boxes (after the boxes in every order: contacts, the tree).
  Simulation(const VehicleModel& model, std::vector<Box> obstacles, const VehicleState& initial, double dt_s,
             std::vector<Box> moving = {}, std::vector<Mesh> meshes = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one physics step holding the command (already clamped by the caller or not: it is clamped
  /// here).
  void step(const Command& command);
  /// Places moving obstacle i (in the order given to the constructor) for the next step: its centre now and
  /// its velocity over the step. Non-finite values leave it where it was, at rest.
  void moveObstacle(std::size_t i, const Eigen::Vector3d& center_W, const Eigen::Vector3d& velocity_W);
  /// Takes moving obstacle i out of the simulation until it is moved again: its box leaves the collision
  /// space and its kinematic body the ODE world (a few are kept for the next obstacle moved back in), so one
  /// far from the vehicle costs a step nothing, not even the walk over ODE's bodies. Where the caller knows
  /// it cannot touch the vehicle this step, the step is the same, bit for bit, as with it in place.
  void parkObstacle(std::size_t i);

  /// The air's velocity at the vehicle for the next steps (world frame): drag acts on the velocity relative
  /// to it. Non-finite values keep the last wind.
  void setWind(const Eigen::Vector3d& wind_W);
  const Eigen::Vector3d& wind() const;

  const VehicleState& state() const;
  /// Puts the vehicle in `state` (position, attitude, velocities, rotor thrusts); contacts cleared. Obstacles
  /// and wind stay as they are.
  void reset(const VehicleState& state);
  /// Contacts found in the last step (empty when none).
  const std::vector<Contact>& contacts() const;
  double time_s() const;
  double dt_s() const;
  const VehicleModel& model() const;
  const std::vector<Box>& obstacles() const;
  /// The moving obstacles where they are now.
  const std::vector<Box>& movingObstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::vehicle

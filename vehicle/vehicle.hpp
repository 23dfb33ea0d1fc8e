// The simulated quadrotor: a constant model, a mutable ODE-backed world.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <type_traits>
#include <vector>

#include "command.hpp"
#include "core/param_info.hpp"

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

/// VehicleModel described once (core/param_info.hpp), in the scenario file's order: keys, units and physical
/// ranges for the scenario's "vehicle" section (the reader and writer, and its checks). Not sign checks only:
/// ODE aborts (dxNormalize4) on a 1e-300 kg body or a 1e300 m/s^2 gravity, and a thrust that overflows to inf
/// fails deep in the plant. The bounds hold anything from a 1 g micro drone to a 10 t lifter; the shipped
/// vehicles sit well inside. max_tilt is listed in degrees (core::Degrees: the visitor converts).
template <core::ParamsOf<VehicleModel> M, class V>
void visitParams(M&& m, V& v) {
  using core::ParamInfo;
  using core::Range;
  v(ParamInfo{"mass", "kg", Range{1e-3, 1e4}}, m.mass_kg);
  v(ParamInfo{"inertia", "kg m^2", Range{1e-8, 1e4}}, m.inertia_kgm2);
  v(ParamInfo{"arm_radius", "m", Range{1e-3, 100.0}}, m.arm_radius_m);
  v(ParamInfo{"gravity", "m/s^2", Range{0.0, 100.0}}, m.gravity_mps2);
  v(ParamInfo{"drag_linear", "N s/m", Range{0.0, 1e4}}, m.drag_linear_nspm);
  v(ParamInfo{"drag_quadratic", "N s^2/m^2", Range{0.0, 1e4}}, m.drag_quadratic_ns2pm2);
  v(ParamInfo{"rotor_time_constant", "s", Range{0.0, 10.0}}, m.rotor_time_constant_s);
  v(ParamInfo{"yaw_moment_per_thrust", "m", Range{0.0, 10.0, true, false}}, m.yaw_moment_per_thrust_m);
  v(ParamInfo{"max_thrust", "N", Range{0.0, 1e7, true, false}}, m.limits.max_thrust_n);
  v(ParamInfo{"max_tilt_deg", "deg", Range{0.0, 90.0, true, true}},
    core::Degrees<std::remove_reference_t<decltype((m.limits.max_tilt_rad))>>{m.limits.max_tilt_rad});
  v(ParamInfo{"max_yaw_rate", "rad/s", Range{0.0, 100.0, true, false}}, m.limits.max_yaw_rate_radps);
  v(ParamInfo{"kp_tilt", "N m/rad", Range{0.0, 1e6}}, m.gains.kp_tilt_nm_per_rad);
  v(ParamInfo{"kd_tilt", "N m s/rad", Range{0.0, 1e6}}, m.gains.kd_tilt_nms_per_rad);
  v(ParamInfo{"kp_yaw_rate", "N m s/rad", Range{0.0, 1e6}}, m.gains.kp_yaw_rate_nms_per_rad);
}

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

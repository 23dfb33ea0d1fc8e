// The improved assist: the paper's field (field.hpp, unchanged) with the changes the safety suite
// (`pavtrainer safety`, docs/safety.md) found necessary, each switchable on its own (docs/field.md, "The
// improved mode"):
//   memory     points that leave the FOV are kept in a local map moved by the vehicle's own motion (world
//              frame, ideal odometry), with a timeout, as PX4's obstacle bins and ArduPilot's proximity
//              database
//   level_fov  eq 4's frustum in the level (heading) frame, as a gimbal-stabilised camera sees: braking
//   nose-up
//              does not tilt the view away from low obstacles
//   no_dilution eq 13's n counts only the approaching members of U (v_vo > 0): points that push nothing do
//   not
//              weaken the force of those that do
//   standoff   a spring toward a minimum stand-off for slow or tangential motion near a surface (the paper's
//              field is zero there): F = -k (d_s - r) n per point inside d_s, k saturating F_max at the hull
//   damping    a damper on v_vo inside the stand-off, critically damped for the linearised vehicle
//   authority  near a surface the assist wins: the part of the pilot's command that pushes toward the nearest
//              point is removed, fully at the stand-off, fading to none at the stand-off plus the braking
//              distance; far from surfaces the paper's plain sum
//   omni       the field sees every point within the SOI in every direction (a 360 deg proximity sensor), not
//              only the camera's frustum: a mover on a collision course from outside the FOV (a constant
//              bearing beyond its half-angle) is never in the frustum until it is too late
//   ramp       eq 11's step at v_vo = 0 becomes a ramp: a point's force grows linearly with its approach
//   speed
//              up to a_max * ramp_s, then is the paper's; with no_dilution the step is no longer scaled down
//              by the approaching share and makes a relay in front of a face, its sign following the drift
//   slew       the force's growth is rate-limited (F_max per slew_s per axis); a release is taken at once
//   ground     a downward range sensor: near the ground the assist's own correction never cuts thrust
// Pure Eigen and std, no I/O, no clock. State: the memory (preallocated; the tick does not allocate).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "avoidance/param_info.hpp"

namespace pav::avoidance {

/// Which assist the session flies: the paper's field exactly (the default), the improved one, or the safety
/// filter (filter.hpp).
enum class AssistMode { kPaper, kImproved, kFilter };

struct ImprovedParams {
  Switch memory;
  // How long a point out of view is kept [s]. Ideal odometry moves the map exactly; a real one drifts about
  // 1 % of the distance flown, 0.3 m after 10 s at the 3 m/s of a typical encounter: about the stand-off
  // margin (standoff - hull), so older points are not trusted. Moving points are carried at their last
  // velocity.
  double memory_s = 10.0;
  // Cell of the map [m]: repeated sightings of one surface patch merge; well under the spacing of the
  // points the sensors deliver (0.25 m in a 2 m cube of 500 points, the 0.05 m voxel of the cameras at 0.1
  // m).
  double memory_cell_m = 0.1;
  std::size_t memory_capacity = 16384;  // cells kept; beyond it new sightings are not stored (counted)
  Switch level_fov;
  Switch no_dilution;
  Switch standoff;
  // Centre-to-point distance under which the spring acts [m]: the hull (0.165 m) plus the distance a pilot's
  // full push (g tan 45 deg) carries the vehicle from rest during the attitude loop's response (about 0.3 s:
  // 0.44 m) plus the braking at a_max from the speed reached then (0.4 m at 2 m/s): 1.0 m.
  double standoff_m = 1.0;
  Switch damping;
  double damping_ratio = 1.0;  // of the linearised spring-vehicle loop: 1 = critical, no overshoot
  Switch authority;
  // The push the authority rule removes is turned upward, along the surface (the component of world up square
  // to the nearest point's direction), as thrust of the same acceleration: the way over an obstacle the
  // paper's field finds (SS V, the climb over the cube), and no local minimum in front of a face where a
  // sideways choice would flip with every point's noise. Needs authority.
  Switch deflect;
  Switch slew;
  // The force's rate limit: from 0 to F_max in no less than this [s], per axis (after the F_max cap). The
  // tilt loop needs 0.27 s to reach 90 % of a step (docs/vehicle.md): a force that turns faster only shakes
  // the vehicle (ping-pong) without moving it anywhere else.
  double slew_s = 0.27;
  Switch omni;
  Switch ramp;
  // The approach speed at which a point's force reaches the paper's: the speed a_max sheds in this time [s].
  // The tilt loop needs 0.27 s to respond (docs/vehicle.md): a force that switches fully within a smaller
  // change of speed than the vehicle can make in that time is a relay (it flips before the vehicle answers).
  double ramp_s = 0.27;
  // The ground the field does not see (no sensor samples it): a downward range sensor gives the height
  // above it, and near it the assist's own correction never cuts thrust — fully at the stand-off, fading to
  // none beyond it plus the braking distance of the descent (the authority rule's band, with the ground as
  // the surface). A wall's points above a low vehicle outnumber those below it (the ground cuts them off),
  // so the field's resultant pushes down, into a surface it does not know. The pilot's own command is
  // untouched: landing stays the pilot's.
  Switch ground;
};

/// ImprovedParams described once (keys, units, ranges), as FieldParams: for validate() and the scenario's
/// "assist" section. The switches are listed as Switch (read and written as true/false).
template <ParamsOf<ImprovedParams> P, class V>
void visitParams(P&& p, V& v) {
  v(ParamInfo{"memory", "", kAnyNumber, "true or false"}, p.memory);
  v(ParamInfo{"memory_s", "s", Range{0.0, 600.0, true, false}}, p.memory_s);
  v(ParamInfo{"memory_cell", "m", Range{1e-3, 10.0}}, p.memory_cell_m);
  v(ParamInfo{"level_fov", "", kAnyNumber, "true or false"}, p.level_fov);
  v(ParamInfo{"no_dilution", "", kAnyNumber, "true or false"}, p.no_dilution);
  v(ParamInfo{"standoff", "", kAnyNumber, "true or false"}, p.standoff);
  v(ParamInfo{"standoff_m", "m", Range{0.0, 100.0, true, false}, "and beyond vehicle.arm_radius"},
    p.standoff_m);
  v(ParamInfo{"damping", "", kAnyNumber, "true or false"}, p.damping);
  v(ParamInfo{"damping_ratio", "", Range{0.0, 10.0, true, false}}, p.damping_ratio);
  v(ParamInfo{"authority", "", kAnyNumber, "true or false"}, p.authority);
  v(ParamInfo{"deflect", "", kAnyNumber, "true or false"}, p.deflect);
  v(ParamInfo{"slew", "", kAnyNumber, "true or false"}, p.slew);
  v(ParamInfo{"slew_s", "s", Range{0.0, 10.0, true, false}}, p.slew_s);
  v(ParamInfo{"omni", "", kAnyNumber, "true or false"}, p.omni);
  v(ParamInfo{"ramp", "", kAnyNumber, "true or false"}, p.ramp);
  v(ParamInfo{"ramp_s", "s", Range{0.0, 10.0, true, false}}, p.ramp_s);
  v(ParamInfo{"ground", "", kAnyNumber, "true or false"}, p.ground);
}

/// Throws std::invalid_argument "assist.KEY = VALUE: RULE" for a value out of range. hull_m: the vehicle's
/// arm radius (the stand-off must lie beyond it).
void validate(const ImprovedParams& params, double hull_m);

/// What the improved assist computed in a tick besides eq 13's CloudField.
struct ImprovedTick {
  std::size_t n_memory = 0;       // remembered points out of view that entered the field this tick
  std::size_t n_approaching = 0;  // members of U with v_vo > 0 (n with no_dilution)
  std::size_t n_dropped = 0;      // sightings the full memory could not store
  double nearest_m = 0.0;         // nearest point the field used (fresh in view or remembered); +inf: none
  Eigen::Vector3d nearest_dir_B = Eigen::Vector3d::Zero();  // unit, toward it
  // Unit, toward the surface within the stand-off: the resultant of the stand-off pushes of the points
  // within 60 deg of nearest_dir_B (nearest_dir_B when none pushes); the authority rule's direction.
  Eigen::Vector3d surface_dir_B = Eigen::Vector3d::Zero();
  double approach_mps = 0.0;  // v_vo toward the nearest point
  Eigen::Vector3d standoff_force_B = Eigen::Vector3d::Zero();
  double authority = 0.0;  // alpha in [0, 1]: how much of the pilot's push toward the surface is removed
  double ground = 0.0;     // in [0, 1]: how much of the assist's thrust cut is removed near the ground
};

/// The improved assist of one session: the field over the cloud and the memory, and the authority rule.
class ImprovedAssist {
 public:
  /// hull_m: the vehicle's arm radius; hover_thrust_n: m g (the pilot's vertical push is thrust above it).
  ImprovedAssist(const FieldParams& field, const ConverterParams& converter, const ImprovedParams& params,
                 double hull_m, double hover_thrust_n);

  /// Eq 13 with the changes switched on. points_B / velocities_B (empty: static) as the sensor delivers them
  /// (valid false: no fresh data; the memory still serves); the vehicle's true pose and velocity (ideal
  /// odometry) and the time. Never throws.
  CloudField update(std::span<const Eigen::Vector3f> points_B, std::span<const Eigen::Vector3f> velocities_B,
                    bool valid, const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB,
                    const Eigen::Vector3d& v_WB_W, double t_s);

  /// The authority rule on the converter's correction, given the pilot's command of this tick: returns the
  /// correction minus alpha times the pilot's push toward the surface (in eq 14's units), so the pilot plus
  /// the result pushes no further in; with deflect, that push's acceleration is given back along the
  /// surface, upward. Then the ground rule: near the ground a thrust cut of the result is removed. Unchanged
  /// when both switches are off or nothing is near.
  Correction authority(const Correction& assist, double pilot_roll, double pilot_pitch,
                       double pilot_thrust_n) const;

  const ImprovedTick& last() const { return tick_; }
  std::size_t memorySize() const { return memory_.size(); }

 private:
  struct Cell {
    Eigen::Vector3d p_W;
    Eigen::Vector3d v_W;
    double t_seen;
    std::uint64_t key;
    std::uint64_t seen_tick;  // the tick it was last seen (tick_count_)
  };
  struct Scan;
  struct Sums;
  Correction authorityRule(const Correction& assist, double pilot_roll, double pilot_pitch,
                           double pilot_thrust_n) const;
  // The steps of update(): one point into the sums, the sensed cloud, the remembered points, the average and
  // the stand-off, the slew limit, the authority and ground bands.
  void use(const Eigen::Vector3d& p_B, double r, const Eigen::Vector3d& v_WP_B, const Scan& fr, Sums& sums,
           CloudField& out);
  void senseCloud(std::span<const Eigen::Vector3f> points_B, std::span<const Eigen::Vector3f> velocities_B,
                  const Eigen::Vector3d& p_WB, double t_s, const Scan& fr, Sums& sums, CloudField& out);
  void recallMemory(bool valid, const Eigen::Vector3d& p_WB, double t_s, const Scan& fr, Sums& sums,
                    CloudField& out);
  void resultant(const Sums& sums, CloudField& out);
  Eigen::Vector3d slewed(const Eigen::Vector3d& force_B, double t_s);
  void authorityBands(const Eigen::Vector3d& p_WB, const Eigen::Vector3d& v_WB_W);
  bool inFov(const Eigen::Vector3d& p) const;
  void remember(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W, double t_s, std::size_t i);
  void reindex();
  std::uint64_t keyOf(const Eigen::Vector3d& p_W) const;
  std::size_t slotOf(std::uint64_t key) const;

  FieldParams field_, field_all_;  // field_all_: no FOV (the FOV is applied before)
  ConverterParams converter_;
  ImprovedParams params_;
  double hull_m_, hover_thrust_n_;
  Eigen::Vector3d up_B_ = Eigen::Vector3d::UnitZ();  // world up in the body frame, this tick
  Frustum frustum_;
  double spring_, damper_;                            // force units per m, per m/s
  double ramp_mps_ = 0.0;                             // the ramp's full speed (0: off)
  Eigen::Vector3d slewed_ = Eigen::Vector3d::Zero();  // the rate-limited force of the last tick
  double t_last_ = 0.0;
  bool started_ = false;
  struct Spring {
    Eigen::Vector3d dir_B;  // unit, toward the point
    double push;            // its spring and damper push, > 0
  };
  std::vector<Spring> springs_;  // this tick's points within the stand-off (grows only: the tick does not
                                 // allocate once it has seen its largest set)
  std::vector<Cell> memory_;
  std::vector<std::int32_t> index_;      // open addressing: slot -> memory_ index, -1 empty
  std::vector<std::int32_t> last_cell_;  // sensor point i -> the memory_ index it was stored in (a hint)
  std::uint64_t tick_count_ = 0;
  std::size_t mask_ = 0;
  int shift_ = 63;  // 64 - log2(slots)
  ImprovedTick tick_;
};

}  // namespace pav::avoidance

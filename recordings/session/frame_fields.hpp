// The frame's fields, described once (in the style of Drake's Serialize): each field is visited with its
// JSON key, unit and meaning, in the order a session file writes them. The writer, the reader,
// frameDifference and the CSV export all walk this list, so a field added here appears in all four;
// tests/recordings/frame_fields_test.cpp keeps assets/schema/session-v1.schema.json in step with it.
#pragma once

#include <type_traits>

#include "recordings/session/session.hpp"

namespace pav::recordings {

/// How a field appears in a frame object.
enum class Presence {
  kAlways,   // always written (an empty optional as null); a reader requires the key
  kWhenSet,  // written only when set. Fields added after format 1's first release, and fields only some
             // sessions have: a reader takes a missing key as absent, frameDifference skips the field when
             // the recorded frame lacks it
};

/// What a visitor learns about a field besides its value.
struct FieldInfo {
  const char* key;      // JSON key
  const char* unit;     // SI unit, "" where there is none
  const char* meaning;  // one line
  // CSV column names of the components, comma separated. nullptr: the key for a scalar; key_x, key_y, key_z
  // for a vector; key_roll, key_pitch, key_yaw_rate, key_thrust for a command.
  const char* columns = nullptr;
  Presence presence = Presence::kAlways;
};

namespace detail {

// One body for Frame and const Frame.
template <class F, class V>
void visitFrame(F& f, V& v) {
  static_assert(std::is_same_v<std::remove_const_t<F>, Frame>);
  using P = Presence;
  v(FieldInfo{"tick", "physics ticks", "integer time since the start"}, f.tick);
  v(FieldInfo{"t", "s", "tick / physics_hz"}, f.t_s);
  v(FieldInfo{"position", "m", "p_WB, world ENU", "x,y,z"}, f.p_WB);
  v(FieldInfo{"velocity", "m/s", "v_WB_W", "vx,vy,vz"}, f.v_WB_W);
  v(FieldInfo{"attitude_rpy", "rad", "Z-Y-X Euler angles of R_WB (+pitch nose down)", "roll,pitch,yaw"},
    f.rpy_rad);
  v(FieldInfo{"pilot", "rad, rad, rad/s, N",
              "the pilot's shaped command (the hover hold while input is lost)"},
    f.pilot);
  v(FieldInfo{"avoidance", "rad, rad, rad/s, N", "the converter's correction (zero with the assist off)",
              "assist_roll,assist_pitch,assist_yaw_rate,assist_thrust"},
    f.avoidance);
  v(FieldInfo{"total", "rad, rad, rad/s, N", "pilot + avoidance, clamped: what the vehicle flies"}, f.total);
  v(FieldInfo{"pilot_raw", "full scale", "raw stick axes [roll, pitch, yaw, throttle] in [-1, 1]",
              "raw_roll,raw_pitch,raw_yaw,raw_throttle"},
    f.pilot_raw);
  v(FieldInfo{"pilot_connected", "", "false: no pilot input this tick (the vehicle holds a level hover)"},
    f.pilot_connected);
  v(FieldInfo{"sensor_valid", "", "false: the cloud was stale or missing; no correction this tick"},
    f.sensor_valid);
  v(FieldInfo{"f_rep", "", "eq 13's force, body FLU"}, f.F_rep_B);
  v(FieldInfo{"f_capped", "", "eq 13's force after the F_max cap"}, f.F_capped_B);
  v(FieldInfo{"n_points", "count", "cloud size"}, f.n_points);
  v(FieldInfo{"n_in_soi", "count", "n = |U|"}, f.n_in_soi);
  v(FieldInfo{"n_nonfinite", "count", "points skipped as NaN/inf"}, f.n_nonfinite);
  v(FieldInfo{"n_beyond_braking", "count", "points of U approaching with r <= r_m (eq 3's infinite branch)",
              nullptr, P::kWhenSet},
    f.n_beyond_braking);
  v(FieldInfo{"closest_point", "m",
              "vehicle centre to the nearest cloud point at any bearing; null: empty cloud"},
    f.closest_point_m);
  v(FieldInfo{"clearance", "m", "vehicle hull to the nearest obstacle surface; null: no obstacles"},
    f.clearance_m);
  v(FieldInfo{"in_contact", "", "the vehicle touched something in the previous physics step"}, f.in_contact);
  v(FieldInfo{"f_rep_optical", "", "experiment sessions: eq 13's force on the left camera's optical axes",
              nullptr, P::kWhenSet},
    f.F_rep_C);
  v(FieldInfo{"control_optical", "", "experiment sessions: the converter's inputs on the optical axes",
              nullptr, P::kWhenSet},
    f.control_C);
  // Last, so the bytes of every field before it do not depend on the components a session ran.
  v(FieldInfo{"extra", "", "the session components' fields, {name: number or null}", nullptr, P::kWhenSet},
    f.extra);
}

}  // namespace detail

/// Calls v(FieldInfo, member) for every field of f, in file order. V overloads operator() for the member
/// types: std::int64_t, double, Eigen::Vector3d, vehicle::Command, std::array<double, 4>, bool, std::size_t,
/// std::optional of double, std::size_t and Eigen::Vector3d, and std::vector<FrameExtra>.
template <class V>
void visitFields(Frame& f, V& v) {
  detail::visitFrame(f, v);
}
template <class V>
void visitFields(const Frame& f, V& v) {
  detail::visitFrame(f, v);
}

}  // namespace pav::recordings

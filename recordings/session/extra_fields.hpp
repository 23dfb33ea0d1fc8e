// The names of the frame fields session components write (Frame::extra, docs/session-format.md), spelled once
// for the component that writes them and the readers that look them up (analysis, lessons, the report).
#pragma once

namespace pav::recordings {

/// A haptic cue's fields (trainer/session/haptic_cue.hpp), in the order written.
namespace haptic_fields {
inline constexpr const char* kPrefix = "haptics.";  // every field of the cue starts with it
inline constexpr const char* kLaw = "haptics.law";  // 1 force, 2 stiffness, 3 vibration
inline constexpr const char* kCueRoll = "haptics.cue_roll";
inline constexpr const char* kCuePitch = "haptics.cue_pitch";
inline constexpr const char* kCueThrottle = "haptics.cue_throttle";
inline constexpr const char* kStiffnessRoll = "haptics.stiffness_roll";
inline constexpr const char* kStiffnessPitch = "haptics.stiffness_pitch";
inline constexpr const char* kStiffnessThrottle = "haptics.stiffness_throttle";
inline constexpr const char* kVibration = "haptics.vibration";
inline constexpr const char* kIntensity = "haptics.intensity";
inline constexpr const char* kSaturated = "haptics.saturated";  // 0 or 1
inline constexpr const char* kPotential = "haptics.potential";  // null: a point within its braking distance
inline constexpr const char* kTtc = "haptics.ttc";              // s; null: nothing approaching
}  // namespace haptic_fields

/// The airspace monitor's fields (docs/airspace.md).
namespace airspace_fields {
inline constexpr const char* kAirwayDeviation = "airway.deviation";      // m outside the corridor; 0 inside
inline constexpr const char* kTrafficSeparation = "traffic.separation";  // m to the nearest PAV; null: none
inline constexpr const char* kTrafficIntrusion = "traffic.intrusion";    // the worst intrusion, fraction
}  // namespace airspace_fields

}  // namespace pav::recordings

// The session record, format version 1 (docs/session-format.md, assets/schema/session-v1.schema.json):
// header, frames at the control rate, events, summary.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recordings/scenario.hpp"
#include "vehicle/command.hpp"

namespace pav::recordings {

/// A frame field written by a session component (haptics, traffic, lessons, a test's component), not by the
/// loop. Names match ^[a-z][a-z0-9_.]*$ ("haptics.force_n"; validExtraName); an absent value is written as
/// null.
struct FrameExtra {
  std::string name;
  std::optional<double> value;
};

/// One control tick of everything the loop computed. Its fields are described once, with their keys, units
/// and meanings, in recordings/frame_fields.hpp: the writer, reader, frameDifference and CSV export follow
/// it.
struct Frame {
  std::int64_t tick = 0;  // physics ticks since the start
  double t_s = 0.0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw of R_WB
  vehicle::Command pilot, avoidance, total;
  std::array<double, 4> pilot_raw{0.0, 0.0, 0.0, 0.0};  // raw stick axes [roll, pitch, yaw, throttle]
  bool pilot_connected = true;
  bool sensor_valid = true;  // false: the cloud was stale or missing; no correction this tick
  Eigen::Vector3d F_rep_B = Eigen::Vector3d::Zero();     // eq 13
  Eigen::Vector3d F_capped_B = Eigen::Vector3d::Zero();  // after the F_max cap
  std::size_t n_points = 0, n_in_soi = 0, n_nonfinite = 0;
  // Points of U approaching with r <= r_m (avoidance::CloudField::n_beyond_braking). Absent in sessions
  // recorded before it existed.
  std::optional<std::size_t> n_beyond_braking;
  std::optional<double> closest_point_m;  // nearest cloud point, any bearing; none for an empty cloud
  std::optional<double> clearance_m;  // vehicle hull to the nearest obstacle surface; none without obstacles
  bool in_contact = false;
  // Camera experiments (pavtrainer experiment): eq 13's force and the converter's inputs on the left camera's
  // optical axes (x right, y down, z forward); written only when present.
  std::optional<Eigen::Vector3d> F_rep_C, control_C;
  std::vector<FrameExtra> extra;  // the components' fields, in their order; written last, only when non-empty
};

/// True when name can be a FrameExtra name: ^[a-z][a-z0-9_.]*$ (what the schema allows, safe as a CSV
/// column).
bool validExtraName(std::string_view name);

/// Event types: the runner writes them, metrics and tests read them (docs/session-format.md). One spelling.
namespace events {
inline constexpr const char* kSoiEnter = "soi_enter";  // the first point entered the SOI
inline constexpr const char* kSoiExit = "soi_exit";
inline constexpr const char* kCloudNonfinite = "cloud_nonfinite";  // points with NaN/inf were skipped
inline constexpr const char* kCloudFinite = "cloud_finite";
inline constexpr const char* kSensorStale = "sensor_stale";  // the newest cloud is older than max_age
inline constexpr const char* kSensorFresh = "sensor_fresh";
inline constexpr const char* kFault = "fault";  // a capture failed, or a stage degraded to no correction
inline constexpr const char* kPilotDisconnect = "pilot_disconnect";  // input lost: level hover hold
inline constexpr const char* kPilotConnect = "pilot_connect";
inline constexpr const char* kCollision = "collision";  // a contact episode with an obstacle begins
inline constexpr const char* kGroundContact = "ground_contact";
// The airspace (issue 12; trainer/session/airspace_monitor.hpp, recordings/airspace.hpp):
inline constexpr const char* kGate = "gate";                 // a gate passed (through its rectangle)
inline constexpr const char* kGateMissed = "gate_missed";    // its plane crossed outside it, or skipped
inline constexpr const char* kAirwayEnter = "airway_enter";  // into an airway's corridor (its layer)
inline constexpr const char* kAirwayExit = "airway_exit";
inline constexpr const char* kGeofence = "geofence";  // into an active geofence
inline constexpr const char* kGeofenceExit = "geofence_exit";
inline constexpr const char* kWrongWay = "wrong_way";  // a one-way airway flown against its direction
inline constexpr const char* kSpeeding = "speeding";   // above the airway's speed limit
inline constexpr const char* kLosStart = "los_start";  // a loss of separation with a traffic PAV begins
inline constexpr const char* kLosEnd = "los_end";
inline constexpr const char* kConflict = "conflict";  // a loss predicted within the look-ahead
}  // namespace events

/// Something that happened at a tick (types: events:: above and what components add).
struct Event {
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::string type;
  std::string detail;
};

/// The slowest point of the approach: minimum forward (+x) speed while points were in the SOI.
struct StopPoint {
  double t_s = 0.0;
  double speed_mps = 0.0;  // forward speed there
  bool stopped = false;    // speed_mps <= 0.1 m/s: the vehicle came to a stop
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  double clearance_m = 0.0;      // hull to the obstacle surface
  double closest_point_m = 0.0;  // centre to the nearest cloud point
};

/// Human-factors metrics (docs/metrics.md). Empty: not defined for this session.
struct Metrics {
  std::optional<double> min_separation_m;              // min clearance, hull to obstacle surface
  std::optional<double> min_ttc_s;                     // min time to collision: clearance / closing speed
  double time_below_clearance_s = 0.0;                 // time with clearance under the threshold
  int collisions = 0;                                  // contact episodes with obstacles
  double stick_rms_roll = 0.0, stick_rms_pitch = 0.0;  // raw axes, full scale 1
  double stick_reversal_rate_hz = 0.0;                 // roll and pitch direction changes per second
  double assist_share = 0.0;                           // |assist| / (|pilot| + |assist|), roll and pitch
  double disagreement = 0.0;                 // share of assisted ticks where pilot and assist oppose
  int force_sign_reversals = 0;              // sign changes of F_rep x or y
  int bounces = 0;                           // local minima of clearance inside the SOI
  std::optional<double> standoff_m;          // median clearance while stopped inside the SOI
  std::optional<double> completion_time_s;   // first time past every obstacle in +x
  std::optional<double> airway_deviation_m;  // RMS distance from the airway centreline (no airways yet)
};

struct Summary {
  std::string status = "completed";  // completed | aborted
  double duration_s = 0.0;
  std::optional<double> min_clearance_m;
  std::optional<double> min_closest_point_m;
  std::optional<StopPoint> stop;
  bool passed_obstacles = false;  // ended beyond every obstacle's far face in +x
  bool climbed_over = false;      // passed them above their tops
  double max_altitude_m = 0.0;
  int collisions = 0;  // contact episodes with obstacles
  int ground_contacts = 0;
  Eigen::Vector3d final_position_W = Eigen::Vector3d::Zero();
  Metrics metrics;
};

inline constexpr const char* kSessionFormat = "pavtrainer-session";
inline constexpr int kSessionFormatVersion = 1;

struct Session {
  std::string software_version;
  std::string software_commit;
  std::string created_utc;  // outside the simulation: the only wall-clock value, not part of replay
  std::string participant;  // study participant id (fly --participant)
  std::string condition;    // condition label (fly --condition), grouping for analyze
  std::string scenario_path;
  std::string replay_of;               // the session this one re-flew (replay --set), else empty
  std::vector<std::string> overrides;  // the --set key=value applied to the scenario
  Scenario scenario;
  std::string sensor = "points";
  std::string pilot = "cruise";                                     // pilot type
  std::string input_device_name, input_device_guid, input_mapping;  // empty for scripted pilots
  std::vector<Frame> frames;
  std::vector<Event> events;
  Summary summary;
};

/// Writes the session to path atomically: a temporary file beside it, fsync,
/// rename. A reader never sees half a session; on failure nothing is left and
/// std::runtime_error names the path.
void writeSession(const Session& session, const std::string& path);

/// The session as JSON text (what writeSession writes).
std::string sessionJson(const Session& session);

/// One frame as the session file and the journal write it: a single line of JSON, no newline.
std::string frameText(const Frame& frame);

/// The first field in which two frames differ bit for bit (as written to a file: NaN and null alike), as
/// "key: recorded VALUE, replayed VALUE" (an extra as "extra.NAME"); empty when identical. A field the
/// recorded frame lacks (written only when set, like n_beyond_braking in a session older than it) is not
/// compared, so sessions recorded before a field existed still replay.
std::string frameDifference(const Frame& recorded, const Frame& replayed);

}  // namespace pav::recordings

// The session record, format version 1 (docs/session-format.md, assets/schema/session-v1.schema.json):
// header, frames at the control rate, events, summary.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "input/human_operator.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/sagat.hpp"
#include "recordings/session/tlx.hpp"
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
/// and meanings, in recordings/session/frame_fields.hpp: the writer, reader, frameDifference and CSV export
/// follow it.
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
inline constexpr const char* kAssistOn = "assist_on";  // the pilot turned the assist on (live view, replay)
inline constexpr const char* kAssistOff = "assist_off";
// The safety filter (assist.mode = filter, docs/field.md): outside the assumptions of its guarantee.
inline constexpr const char* kFilterBreach = "filter_breach";  // a point inside its braking barrier (h < 0)
inline constexpr const char* kFilterClear = "filter_clear";    // every barrier met again
inline constexpr const char* kFilterInfeasible = "filter_infeasible";  // no command met every bound
inline constexpr const char* kFilterFeasible = "filter_feasible";
inline constexpr const char* kVehicleReset = "vehicle_reset";  // the pilot put the vehicle back at the start
inline constexpr const char* kPilotEnd = "pilot_end";  // the pilot ended the session (window closed, quit)
// The pilot switched the assisted flight mode (input/flight_mode.hpp; the M key, a pad button, replay); the
// detail starts with the new mode's name: "position (from altitude)" (flightModeOfEvent).
inline constexpr const char* kFlightMode = "flight_mode";
// The airspace (trainer/session/airspace_monitor.hpp, recordings/analysis/airspace_metrics.hpp):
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
// Vertiports (docs/airspace.md, "Vertiports"):
inline constexpr const char* kTakeoff = "takeoff";           // the vehicle left the pad it rested on
inline constexpr const char* kLanded = "landed";             // came to rest on a pad, touchdown within limits
inline constexpr const char* kHardLanding = "hard_landing";  // came to rest on a pad after a hard touchdown
}  // namespace events

/// Empty when type can be an event's type, else the rule it breaks (readers refuse the session, naming the
/// event): a runner's type above (or one the schema reserves: assist_on, assist_off, gate), or a session
/// component's own, "<component>_<what>" in lower_snake case whose first word is none of the runner's (soi,
/// cloud, sensor, pilot, ground, assist, fault, collision, gate): "haptics_saturated" is a component's,
/// "soi_entr" a misspelt runner type, "meteor" nobody's.
std::string eventTypeProblem(std::string_view type);

/// How a contact episode began (collision and ground_contact events): what was hit, where, how hard.
struct Impact {
  std::optional<int> obstacle_id;  // the obstacle's id; none: the ground
  // Closing speed along the contact normal over the step before contact: -(v_vehicle - v_obstacle) . n
  // (a moving obstacle's own velocity taken out), not the speed left after the contact step.
  double speed_mps = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // contact point, world
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // contact normal, from the obstacle toward the vehicle
};

/// Something that happened at a tick (types: events:: above and what components add).
struct Event {
  std::int64_t tick = 0;
  double t_s = 0.0;
  std::string type;
  std::string detail;
  std::optional<Impact> impact = std::nullopt;  // collision and ground_contact; absent in older sessions
};

/// The mode a flight_mode event switched to: its detail's first word ("position"); empty for any other event.
std::string flightModeOfEvent(const Event& e);
/// The gate a gate or gate_missed event names ("gate 2 passed in order": 2); none for another event or a
/// detail that names none.
std::optional<int> gateOrderOfEvent(const Event& e);

/// The slowest point of the approach: minimum forward (+x) speed while points were in the SOI.
struct StopPoint {
  double t_s = 0.0;
  double speed_mps = 0.0;   // forward speed there
  bool stopped = false;     // speed_mps <= 0.1 m/s and not in contact: the vehicle came to a stop
  bool in_contact = false;  // the slowest point was against something: an impact, not a stop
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
  // Share of assisted ticks where pilot and assist oppose; empty when the assist never acted (off, or no
  // point ever in the SOI); 0 for a pilot that never opposes it.
  std::optional<double> disagreement;
  int force_sign_reversals = 0;      // sign changes of F_rep x or y
  int bounces = 0;                   // local minima of clearance inside the SOI
  std::optional<double> standoff_m;  // median clearance while stopped inside the SOI, before any collision
  std::optional<double> completion_time_s;  // first time past every obstacle in +x
};

/// The outcome in one word (docs/metrics.md): no contact, contacts at touch speeds only, or an impact.
inline constexpr const char* kOutcomeSafe = "SAFE";
inline constexpr const char* kOutcomeContact = "CONTACT";
inline constexpr const char* kOutcomeCrash = "CRASH";

/// The post-flight statistics every session's summary holds, after Betaflight's post-flight stats
/// (docs/lessons.md#the-debrief). Computed frame by frame (recordings/analysis/debrief.hpp) by both summarize
/// and RunningSummary.
struct Debrief {
  double max_speed_mps = 0.0;    // max |v| (world)
  double max_altitude_m = 0.0;   // max z
  double distance_m = 0.0;       // path length: sum of |p(i) - p(i-1)| over the frames
  double flight_time_s = 0.0;    // the last frame's t
  double time_in_field_s = 0.0;  // time with a point in the SOI (n_in_soi > 0), each frame held to the next
  // Assist authority share: integral of |assist| over integral of (|pilot| + |assist|), |x| = |roll| +
  // |pitch|
  // (= metrics.assist_share); 0 when nobody commanded a tilt.
  double assist_authority_share = 0.0;
  std::optional<double>
      closest_approach_m;                   // min clearance, hull to obstacle surface; none without obstacles
  std::optional<double> closest_traffic_m;  // min distance to a traffic PAV (frames' traffic.separation)
};

/// One criterion of a lesson, as scored (docs/lessons.md).
struct LessonCriterion {
  std::string name;  // gates, time_limit, corridor, clearance, separation, assist
  bool passed = false;
  double points = 0.0, max_points = 0.0;
  std::string detail;  // what was measured, or why it failed
};

/// A lesson's result: its criteria, penalties, score and the reasons it failed (empty when passed).
struct LessonResult {
  std::string name;
  bool passed = false;
  double score = 0.0, max_score = 0.0;  // score = max(0, points earned - penalties)
  int gates_passed = 0, gates_total = 0;
  std::optional<double> completion_time_s;  // the last gate passed (all of them), or none
  std::vector<LessonCriterion> criteria;
  std::vector<std::pair<std::string, double>> penalties;  // what, points taken
  std::vector<std::string> reasons;
};

struct Summary {
  std::string status = "completed";    // completed | aborted | crashed (fly --end-on-collision)
  std::string outcome = kOutcomeSafe;  // SAFE | CONTACT | CRASH
  // The fastest closing speed of the session's impacts (obstacles and ground); none without an impact or
  // when no impact recorded its speed (older sessions).
  std::optional<double> max_impact_speed_mps;
  bool in_contact_at_end = false;  // the last frame is in contact: the vehicle ended against something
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
  Debrief debrief;
  std::optional<LessonResult> lesson;  // a lesson was flown (header lesson): its result
};

inline constexpr const char* kSessionFormat = "pavtrainer-session";
inline constexpr int kSessionFormatVersion = 1;

/// A batch cell's provenance (pavtrainer batch, docs/studies.md): the experiment, its hash, the cell's index
/// and the hash of the resolved cell (what a resumed study compares to skip it). Only batch sessions have
/// one.
struct StudyStamp {
  std::string experiment, experiment_hash, config_hash;
  std::uint64_t cell = 0;
  // The condition's place in the participant's counterbalanced order (0-based); absent in sessions of cells
  // made before it was recorded.
  std::optional<std::uint64_t> position;
};

struct Session {
  std::string software_version;
  std::string software_commit;
  std::string created_utc;  // outside the simulation: the only wall-clock value, not part of replay
  std::string participant;  // study participant id (fly --participant)
  std::string condition;    // condition label (fly --condition), grouping for analyze
  std::string scenario_path;
  std::string replay_of;               // the session this one re-flew (replay --set), else empty
  std::vector<std::string> overrides;  // the --set key=value applied to the scenario
  // What the overrides are: "" (none), "closed_loop" (fly --set: the pilot flew the changed scenario and
  // reacted to it) or "open_loop" (replay --set, --pilot replay: the recorded stick, deaf to the change).
  std::string what_if;
  Scenario scenario;
  std::string sensor = "points";
  std::string pilot = "cruise";                                     // pilot type
  std::string input_device_name, input_device_guid, input_mapping;  // empty for scripted pilots
  // The assisted flight mode the pilot started in (manual | altitude | position: the keyboard, a pad; header
  // flight_mode, absent for pilots without modes and in older sessions); its switches are flight_mode events.
  std::string flight_mode;
  // Provenance of the pilot (docs/session-format.md): the script file flown (after built-in name resolution)
  // and its JSON as read; the simulated participant (operator scripts) with its resolved parameters and seed.
  std::string pilot_script_path, pilot_script_json;  // empty: no script
  std::optional<input::OperatorParams> participant_model;
  std::string haptics = "none";     // the haptic cue law flown ("none": no haptic component)
  std::optional<StudyStamp> study;  // header.study: a batch cell's (absent in every other session)
  // The lesson flown (fly --lesson): its file and its JSON as read; empty: no lesson (docs/lessons.md).
  std::string lesson_path, lesson_json;
  std::vector<Frame> frames;
  std::vector<Event> events;
  // The NASA-TLX answered after the session (fly --tlx): written between the events and the summary.
  std::optional<Tlx> tlx;
  // The SAGAT probes asked during the flight (fly --sagat): written before the tlx block.
  std::optional<Sagat> sagat;
  Summary summary;
};

/// Writes the session to path atomically: a temporary file beside it, fsync,
/// rename. A reader never sees half a session; on failure nothing is left and
/// std::runtime_error names the path. A path ending in .zst (OUT.json.zst) is written zstd-compressed
/// (compressed_file.hpp): the same text, which every reader takes as it takes a plain file.
void writeSession(const Session& session, const std::string& path);

/// The session as JSON text (what writeSession writes).
std::string sessionJson(const Session& session);

class SessionFileWriter;

/// Writes a session file piece by piece, with memory that does not grow with the session's length: the
/// header when constructed, then every frame, then every event, then the summary by finish(), which makes the
/// file appear atomically (a temporary file beside it, fsync, rename, like writeSession). The bytes are those
/// of sessionJson for the same session (compressed when the path ends in .zst). Destroyed before finish() (an
/// error, a bad journal line), it leaves nothing behind. Throws std::runtime_error naming the path when the
/// file cannot be written, std::logic_error for a frame after an event.
class SessionWriter {
 public:
  /// header: the session's header fields (frames, events and summary are not read).
  SessionWriter(const std::string& path, const Session& header);
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  void frame(const Frame& f);
  /// A frame already in its file form (frameText, a journal's frame line), copied as it is.
  void frameText(std::string_view text);
  void event(const Event& e);
  /// The summary (and the SAGAT and TLX blocks before it), then the file appears.
  void finish(const Summary& summary, const std::optional<Tlx>& tlx = std::nullopt,
              const std::optional<Sagat>& sagat = std::nullopt);
  std::size_t frames() const { return frames_; }

 private:
  void maybeFlush();
  std::unique_ptr<SessionFileWriter> file_;
  std::string buffer_;
  std::size_t frames_ = 0, events_ = 0;
  bool in_events_ = false;
};

/// Adds a TLX block to a session file written without one (the questionnaire is answered after the flight):
/// the bytes sessionJson gives for the session with its tlx, written atomically. Throws std::runtime_error
/// naming the path when it is not a complete session file or already has a tlx block; checkTlx's
/// ConfigError for a block out of range.
void addTlxToSession(const std::string& path, const Tlx& tlx);
/// The tlx block as the file holds it: {"ratings": {..}, "raw": .., "source": .., "weighted": .., "weights":
/// {..}} (weighted and weights only when the pairs were asked), one line.
std::string tlxJson(const Tlx& tlx);

/// Adds the SAGAT block (the probes' truths and answers, sagat.hpp) to a session file written without one,
/// before its tlx block if it has one: the bytes sessionJson gives for the session with its sagat, written
/// atomically. Throws like addTlxToSession; checkSagat's ConfigError for a block out of range.
void addSagatToSession(const std::string& path, const Sagat& sagat);
/// The sagat block as the file holds it, one line: {"probes": [{"items": [{"answer": {"kind": "value" |
/// "none" | "unknown", "distance_m", "bearing_deg"}, "correct", "query", "truth": {"distance_m",
/// "bearing_deg"}}], "t", "tick"}], "score", "source"}.
std::string sagatJson(const Sagat& sagat);

/// One frame as the session file and the journal write it: a single line of JSON, no newline.
std::string frameText(const Frame& frame);

/// The first field in which two frames differ bit for bit (as written to a file: NaN and null alike), as
/// "key: recorded VALUE, replayed VALUE" (an extra as "extra.NAME"); empty when identical. A field the
/// recorded frame lacks (written only when set, like n_beyond_braking in a session older than it) is not
/// compared, so sessions recorded before a field existed still replay.
std::string frameDifference(const Frame& recorded, const Frame& replayed);

}  // namespace pav::recordings

// What the live view and the debrief video show over the scene, gathered from the session as it flies
// (HudTracker), and how they draw it (ViewRenderer, view_renderer.hpp). No SDL, GL or ffmpeg here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "avoidance/field.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"

namespace pav::trainer {

/// The three views a key or pad button cycles through.
enum class ViewMode { kChase, kFirstPerson, kTopDown };
ViewMode nextView(ViewMode mode);
const char* viewName(ViewMode mode);

/// A lesson's slot on the HUD: the task (wrapped to the window), its status and its labelled clock, all
/// optional (a plain struct the lessons fill).
struct HudTask {
  std::optional<std::string> text;  // "Fly through the gates in order"
  std::optional<double> time_s;     // the lesson's clock (counting up or down), shown as m:ss.s
  std::string time_label = "TIME";  // what the clock is: "TIME LEFT", "ELAPSED"
  std::string status;               // "passed 0 of 1 gates", "failing: time limit passed" ("" none)
  bool failing = false;             // the status is a criterion lost (drawn in the warning colour)
};

/// The results screen at the end of a windowed flight and of the debrief video: the verdict, each lesson
/// criterion with its points and reason, the penalties and fail reasons, the debrief's figures, the keys.
struct ResultsScreen {
  enum class Tone { kPlain, kGood, kBad, kHeading };
  struct Line {
    std::string text;
    Tone tone = Tone::kPlain;
  };
  std::string title;    // "Lesson obstacle-with-assist" or the scenario's name
  std::string verdict;  // "PASSED 139.5/140", "FAILED 20/140", "SAFE", "CRASH"
  bool good = true;     // the verdict's colour
  std::vector<Line> lines;
  std::string keys;  // "R retry   P watch the replay   Q quit" (the video: none)
};

/// A SAFE session that made no progress at its end (trapped, as in the u-trap): how long it had stalled. The
/// slowest point of the approach (the summary's stop) is within kStuckRadius_m of where the session ended,
/// horizontally, at least kStuckFor_s before the end. None otherwise (contacts, no approach, progress).
inline constexpr double kStuckFor_s = 10.0, kStuckRadius_m = 1.5;
std::optional<double> stuckFor(const recordings::Summary& summary);

/// The results of a finished session, from its summary (lesson result, outcome, debrief) and its SAGAT
/// probes, when it has them (sagatLine).
ResultsScreen resultsScreen(const recordings::Session& session);
/// "awareness (SAGAT)  6 of 8 answers right in 2 probes: obstacle 1/2, gate 2/2, ..." (the queries asked).
std::string sagatLine(const recordings::Sagat& sagat);
/// A score as recorded: "139.5" (never rounded to a whole point), "140".
std::string pointsText(double points);

/// The instructor's timeline under a played-back session: its span, where the playback is, and the events
/// that matter to a debrief (assist toggles, impacts, gates, resets, the SOI, flight-mode switches), each a
/// coloured mark.
struct HudTimeline {
  enum class Kind { kAssist, kImpact, kGate, kGateMissed, kReset, kSoi, kFlightMode, kOther };
  struct Mark {
    double t_s = 0.0;
    Kind kind = Kind::kOther;
  };
  double t0_s = 0.0, t1_s = 0.0, now_s = 0.0;
  std::vector<Mark> marks;
  std::string label;  // "REPLAY x1  [Space] pause ..."
};
/// The timeline of a session's events (the kinds above; others are left out).
HudTimeline timelineOf(const recordings::Session& session);

/// Everything one HUD frame shows.
struct HudState {
  recordings::Frame frame;  // the newest frame
  std::vector<Eigen::Vector3d>
      soi_B;  // the sensed points inside the SOI (body frame), at most a few thousand
  bool assist_on = true;
  bool haptics_available = false, haptics_on = true;
  bool paused = false;
  bool draw_vehicle = true;         // the vehicle's model (first person: never; a test draws without it)
  std::int64_t next_gate = 1;       // order of the next gate to fly (gates passed + 1)
  double collision_until_s = -1.0;  // show the warning until then (simulated time)
  bool in_geofence = false, in_los = false, sensor_stale = false, pad_unplugged = false;
  ViewMode mode = ViewMode::kChase;
  HudTask task;
  std::string flight_mode;   // the pilot's assisted flight mode ("altitude"; flight_mode events), empty: none
  double radar_range_m = 0;  // the radar's radius in metres; 0: twice the SOI
  std::optional<HudTimeline> timeline;  // a played-back session's (the instructor's debrief)
  std::string notice;  // a short line ("assist off", "view: top-down"), shown until notice_until_s
  double notice_until_s = -1.0;
};

/// Keeps a HudState up to date from the session's ticks and events (the live view and the video own one).
class HudTracker {
 public:
  explicit HudTracker(const recordings::Scenario& scenario);
  /// Stage 7: the frame and the tick's reading (its SOI points are copied).
  void control(const TickData& d, const recordings::Frame& f);
  /// The radar's points from a reading taken at the frame's pose: the members of the field's set U
  /// (avoidance::pointField: in the FOV, within r_soi of the braking distance), at most a few thousand.
  void sensed(const SensorReading& reading, const recordings::Frame& f);
  void event(const recordings::Event& e);
  HudState& state() { return state_; }
  const HudState& state() const { return state_; }

 private:
  avoidance::FieldParams field_;
  HudState state_;
};

/// The attitude a frame records (roll, pitch, yaw of R_WB) as a rotation: yaw about z, pitch about y, roll
/// about x (vehicle::eulerRpy's inverse); identity for a non-finite one.
Eigen::Matrix3d frameAttitude(const recordings::Frame& f);

/// The radar's points in a session played back (replay --view), where nothing was sensed: the points sensor
/// (trainer/session/sensor.hpp) read again at each recorded pose against the scenario's world. A "points"
/// session without rate or latency gets the cloud its field counted; a stereo or depth session (whose
/// camera's cloud is not recorded) the obstacles' sampled surface at that pose.
class PlaybackRadar {
 public:
  explicit PlaybackRadar(const World& world, double range_m);
  /// The radar's points for frame f into the tracker (none where the recorded sensor had no data).
  void sense(const recordings::Frame& f, HudTracker& tracker);

 private:
  PointsSensor sensor_;
};

}  // namespace pav::trainer

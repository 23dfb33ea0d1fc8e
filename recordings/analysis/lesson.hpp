// Lessons (docs/lessons.md): a scenario plus a task and pass criteria, scored after the NIST sUAS test
// methods' points. The file format (strictly validated: FILE: FIELD = VALUE: RULE) and the evaluation,
// fed frame by frame and event by event — live by the lesson component (trainer/session/lesson.hpp) and
// from a recorded session by readers (progress) — so both give the same result. Gates are the airspace
// monitor's events (gate, gate_missed), losses of separation its los_start; nothing is re-detected here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "recordings/session/session.hpp"

namespace pav::recordings {

inline constexpr const char* kLessonFormat = "pavtrainer-lesson";

/// The assist a lesson requires: any (the scenario's), forced on, or forced off.
enum class LessonAssist { kAny, kOn, kOff };

struct LessonScore {
  double gate = 10.0;           // per gate passed in order
  double criterion = 20.0;      // per other criterion met (time limit, corridor, clearance, ...)
  double per_s_outside = 5.0;   // penalty per second outside the corridor
  double per_los = 20.0;        // penalty per loss of separation
  double per_collision = 50.0;  // penalty per collision or ground contact
  double per_geofence = 20.0;   // penalty per geofence entry
};

struct LessonSpec {
  std::string name, title, trains, task;
  int order = 0;         // its place in the course (lessons lists by it)
  std::string scenario;  // a built-in scenario name or a path (relative to the lesson's folder)
  std::string pilot;     // the scripted pilot that passes it (fly's --pilot syntax); empty: the scenario's
  std::optional<double> duration_s;  // the flight's length (default: the scenario's)
  double time_limit_s = 0.0;         // all gates by then; without gates: hold this long
  LessonAssist assist = LessonAssist::kAny;
  // The assisted flight mode a keyboard or pad starts in (manual | altitude | position; fly --flight-mode
  // wins); empty: the pilot's default. Scripted pilots have no modes.
  std::string flight_mode;
  // SAGAT freeze probes (its "sagat" block, docs/lessons.md): fly's --sagat and --sagat-queries; "" none.
  std::string sagat, sagat_queries;
  bool gates = true, gates_in_order = true;  // pass every gate of the scenario (in order)
  std::optional<double> corridor_max_deviation_m, corridor_max_time_outside_s;
  std::optional<double> min_clearance_m;
  bool separation = true;  // no loss of separation (checked when the scenario has traffic)
  LessonScore score;
  std::string file;  // where it was read from
  std::string json;  // the lesson as read (compact JSON: the session header holds it)
};

/// Reads and validates a lesson file. Bad input throws ConfigError naming the file, the field and the value.
LessonSpec loadLesson(const std::string& path);
/// The same from JSON text; file names it in errors.
LessonSpec lessonFromJson(const std::string& text, const std::string& file);
/// A session header's lesson content (read from file when it was flown): errors name the session's copy
/// ("the session's header.lesson.content (a copy of FILE)"), not the file, which may well be fine.
LessonSpec lessonFromSession(const std::string& text, const std::string& file);

/// What the HUD shows while a lesson is flown: a small plain struct, copied out each tick.
struct LessonLive {
  std::string task;
  double elapsed_s = 0.0, time_limit_s = 0.0;
  int gates_passed = 0, gates_total = 0;
  std::string verdict =
      "flying";  // "flying", "failing: REASON" (a criterion already lost), "done" (all gates)
};

class LessonEvaluator {
 public:
  /// The scenario as flown (the session header's).
  LessonEvaluator(const LessonSpec& spec, const Scenario& scenario);
  /// Frames in time order; events in any order (they carry their time).
  void frame(const Frame& f);
  void event(const Event& e);
  LessonLive live() const;
  /// The result at the end of the session (status: completed | aborted | crashed).
  LessonResult result(const std::string& status) const;

 private:
  // The criteria of result(), each scored into r; and the penalties, their points taken.
  void gatesCriterion(LessonResult& r) const;
  void timeCriterion(LessonResult& r, const std::string& status) const;
  void corridorCriterion(LessonResult& r) const;
  void otherCriteria(LessonResult& r) const;  // clearance, separation, assist
  double penalties(LessonResult& r) const;

  LessonSpec spec_;
  bool scenario_assist_ = true, has_traffic_ = false, has_airways_ = false;
  std::vector<int> gate_orders_;  // in flying order
  double dt_ = 0.0;               // 1 / control_hz
  double t_ = 0.0;
  bool any_frame_ = false;
  // gates
  std::vector<int> passed_;  // orders passed, in time order
  std::vector<std::string> gate_faults_;
  std::optional<double> last_gate_t_;
  // corridor
  bool entered_ = false;
  double outside_s_ = 0.0, max_dev_ = 0.0;
  std::optional<double> max_dev_t_;
  // clearance
  std::optional<double> min_clearance_;
  double min_clearance_t_ = 0.0;
  int collisions_ = 0, geofences_ = 0;
  // separation
  int los_ = 0;
  std::string first_los_;
  // assist
  std::vector<std::string> assist_faults_;
  bool assist_acted_ = false;
  double assist_acted_t_ = 0.0;
};

/// A recorded session's lesson result (its header's lesson), from its frames and events; none without one.
std::optional<LessonResult> evaluateLesson(const Session& session);

}  // namespace pav::recordings

// The one session runner: `fly`, `experiment`, `replay`, the benchmarks and the tests all tick through it.
//
// A session is a fixed physics step (1/physics_hz) and a control tick every physics_hz/control_hz steps; time
// is the integer tick times dt, never a wall clock. One tick, in this order:
//
//   control phase (on control ticks)
//     0  components: beforeControl         (e.g. pump input events)
//     1  sense       sensor.read            the newest cloud, body frame
//     2  field       fieldFromReading       eq 13 over the reading (stale or failed: no data, no force)
//     3  converter   avoidance::convert     eq 14, F_max cap, dead-band, authority limit
//     4  cues        components: afterConverter   a haptic law reads F_rep and writes its cue
//     5  pilot       pilot.sample           lost input: a level hover hold; no pilot (a tripod): nothing
//     6  sum         vehicle::sumCommands   pilot + assist, clamped; no pilot: total = assist (what would be
//                                           added; nothing flies)
//     7  record      the frame, edge events (SOI, cloud, sensor, pilot), components: afterControl may add
//                    their own fields (Frame::extra) and events; components: onFrame; a component may stop
//   physics phase (every physics tick)
//     8  plant.step(total, t)               the command held over the step; contacts -> events at tick + 1
//
// A frame records the state at the start of the tick and the command applied during the next steps.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/pilot.hpp"
#include "recordings/session/session.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// What every stage of one control tick may read.
struct TickContext {
  std::int64_t tick = 0;  // physics ticks since the start
  double t_s = 0.0;
  const recordings::Scenario& scenario;
  const World& world;
  const vehicle::VehicleState& state;  // at the start of the tick (the true state)
};

/// What the control phase computed, stage by stage.
struct TickData {
  SensorReading reading;             // 1 sense (spans valid until the next read: do not keep them)
  avoidance::CloudField cloud;       // 2 field
  avoidance::Correction correction;  // 3 converter
  input::PilotSample pilot;          // 5 pilot (after the hover-hold substitution)
  vehicle::Command assist, total;    // 6 sum: assist is the correction when the assist is on
};

/// Where components record events: at the current tick, in the session and the journal. A component's own
/// types are "<component>_<what>" (recordings::eventTypeProblem: readers refuse other types).
class EventSink {
 public:
  virtual void emit(const std::string& type, const std::string& detail) = 0;

 protected:
  ~EventSink() = default;
};

/// What components ask of the runner at a control tick (stage 0, after beforeControl): the live view's keys,
/// replay's recorded toggles. The runner applies them before the sensor is read and records each as an event
/// (`assist_on` / `assist_off`, `vehicle_reset`, `flight_mode`), so a replay re-applies them from the events.
struct TickRequests {
  std::optional<bool> assist;  // turn the assist on or off from this tick on
  bool reset = false;          // put the vehicle back at the scenario's initial state
  // The pilot's assisted flight mode from this tick on: the next one in the cycle (the M key, a pad button),
  // or the one given (replay). Ignored for a pilot without modes.
  bool next_flight_mode = false;
  std::optional<input::FlightMode> flight_mode;
};

/// How a component asks to end the session (polled after each control tick).
enum class StopRequest {
  kNone,
  kAbort,     // "aborted": Ctrl-C, SIGTERM
  kComplete,  // "completed" by the pilot (the window closed, quit): recorded as a `pilot_end` event
};

/// A part of the session with a say in the tick: a haptic law or sink, traffic, a lesson checker, the live
/// view, the journal, the pacer. Components run in the order given, at the stages in the header comment. None
/// may throw inside the tick: degrade and emit an event instead.
class SessionComponent {
 public:
  virtual ~SessionComponent() = default;
  /// Stage 0, before the sensor is read.
  virtual void beforeControl(const TickContext&) {}
  /// Stage 4: the field and converter are done, the pilot has not sampled yet. May write frame fields.
  virtual void afterConverter(const TickContext&, const TickData&, recordings::Frame&, EventSink&) {}
  /// Stage 7: the frame holds everything the runner computed. May add fields (Frame::extra) and events.
  virtual void afterControl(const TickContext&, const TickData&, recordings::Frame&, EventSink&) {}
  /// The finished frame, after every component's afterControl (journal, live view, pacing).
  virtual void onFrame(const recordings::Frame&) {}
  /// Every event of the session as it happens (the runner's and the components').
  virtual void onEvent(const recordings::Event&) {}
  /// Stage 0, after every component's beforeControl: ask for an assist toggle or a reset at this tick.
  virtual void requestControls(const TickContext&, TickRequests&) {}
  /// Polled after each control tick: true ends the session as "aborted" (Ctrl-C).
  virtual bool wantsStop() { return false; }
  /// Polled after each control tick, with a reason: aborted (wantsStop) or completed by the pilot.
  virtual StopRequest stopRequest() { return wantsStop() ? StopRequest::kAbort : StopRequest::kNone; }
  /// The tick loop is over (completed, crashed or aborted), before the session is summarised and written:
  /// release what a person feels or sees (motors to zero, a haptic end packet) now, not after a long write.
  virtual void onSessionEnd(bool /*aborted*/) {}
};

/// Components that need the session's compiled world (the live view, the video): called once the world is
/// built, before anything flies or is written; the caller owns what it returns (a throw refuses the run).
using WorldComponents =
    std::function<std::vector<SessionComponent*>(const recordings::Scenario&, const World&)>;

/// Eq 13 over a sensor reading (per-point velocities when it has them); a stale reading is no data: no force.
avoidance::CloudField fieldFromReading(const avoidance::FieldParams& field, const SensorReading& reading,
                                       const Eigen::Vector3d& v_WB_B);

/// The frame fields every session records about the cloud, its force and the converter's cap.
void fillCloudFields(recordings::Frame& f, const avoidance::CloudField& cloud,
                     const avoidance::Correction& correction);

/// A change in whether the sensor gives usable data, as an event of the session.
struct SensorChange {
  std::string type, detail;
};
/// Tracks the sensor's state across ticks (usable starts true): `fault` when a capture failed, `sensor_stale`
/// when the newest cloud is too old, `sensor_fresh` when data is usable again; nothing while it stays the
/// same.
std::optional<SensorChange> sensorChange(bool& usable, const SensorReading& reading);

/// The pilot an experiment session names in its header: nobody flies; replay re-runs the experiment.
inline constexpr const char* kExperimentPilot = "none";

/// A session holding only its header: the scenario and what the pilot (none: an experiment) and sensor say.
recordings::Session sessionHeader(const recordings::Scenario& scenario, const input::Pilot* pilot,
                                  const Sensor& sensor);

/// What one session is flown with. The world, sensor and plant must outlive the call.
struct SessionParts {
  const recordings::Scenario& scenario;
  const World& world;
  Sensor& sensor;
  Plant& plant;
  input::Pilot* pilot = nullptr;  // nullptr: nobody flies (the Section VI tripod)
  std::span<SessionComponent* const> components = {};
  // false: frames go to the components (the journal) only, not into Session::frames, and the summary is
  // computed frame by frame (recordings::RunningSummary): memory does not grow with the session's length.
  bool keep_frames = true;
  // fly --end-on-collision: the first impact (an obstacle or the ground) ends the session as "crashed" at the
  // next control tick, whose frame shows the contact.
  bool end_on_collision = false;
};

/// Runs the session tick by tick (header comment). Same inputs, same bytes.
recordings::Session runSession(const SessionParts& parts);

/// Flies the scenario on the ODE vehicle with the given pilot and sensor over the given world.
recordings::Session runSession(const recordings::Scenario& scenario, const World& world, input::Pilot& pilot,
                               Sensor& sensor, std::span<SessionComponent* const> components = {},
                               bool end_on_collision = false);

/// The impact of a contact that began in the last step, as its event records it ("obstacle 1 at 1.820 m/s
/// closing speed, contact at (10.67, 0.00, 1.00) m").
recordings::Event impactEvent(std::int64_t tick, double t_s, const PlantContact& contact);

/// Flies a scenario headless with its scripted cruise pilot and the scenario's sensor (makeSensor).
recordings::Session runSession(const recordings::Scenario& scenario);

/// The Section VI experiments: the sensor on a tripod (TripodPlant), nobody flying; the OpticalAxes component
/// records force and control on the left camera's optical axes.
recordings::Session runExperiment(const recordings::Scenario& scenario, const World& world, Sensor& sensor,
                                  std::span<SessionComponent* const> components = {},
                                  bool keep_frames = true);

}  // namespace pav::trainer

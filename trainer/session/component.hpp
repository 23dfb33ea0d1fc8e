// What a part of a session sees of the tick, and the interfaces the runner calls (trainer/session/runner.hpp
// has the tick's stages): SessionComponent for the parts with a say in the tick (a haptic law, the airspace
// monitor, the journal, the live view), Assist for the one that turns the sensor's reading into the
// correction (assist.mode). The runner knows no component: the scenario's own come from scenarioComponents()
// (scenario_components.hpp), the rest from its caller.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/pilot.hpp"
#include "recordings/session/session.hpp"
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

/// The assist of a session (assist.mode): the paper's field and converter (eqs 13-14), the improved assist or
/// the safety filter, as makeAssist() picks it. Its state (a memory, the last correction) lives for the
/// session. None may throw inside the tick.
class Assist {
 public:
  virtual ~Assist() = default;
  /// Stages 2-3: d.cloud and d.correction from d.reading (the filter: its constraints; the correction waits
  /// for the pilot's command, stage 6).
  virtual void sense(const TickContext& ctx, TickData& d) = 0;
  /// Stage 6: d.assist from d.correction and the pilot's command (d.pilot; has_pilot false: nobody flies),
  /// zero while the assist is off. May rewrite the frame's forces (the filter's correction is what the cues
  /// render).
  virtual void correct(const TickContext& ctx, bool assist_on, bool has_pilot, TickData& d,
                       recordings::Frame& f) = 0;
  /// Stage 7, before the components' afterControl: the assist's own frame fields (Frame::extra) and events.
  virtual void record(const TickContext&, recordings::Frame&, EventSink&) {}
};

/// An edge detector for a condition that raises one event when it begins and another when it ends.
struct Latch {
  bool on = false;
  /// True when the condition changed since the last update.
  bool update(bool now) {
    if (now == on) return false;
    on = now;
    return true;
  }
};

}  // namespace pav::trainer

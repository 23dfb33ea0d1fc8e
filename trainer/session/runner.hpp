// The one session runner: `fly`, `experiment`, `replay`, the benchmarks and the tests all tick through it.
//
// A session is a fixed physics step (1/physics_hz) and a control tick every physics_hz/control_hz steps; time
// is the integer tick times dt, never a wall clock. The runner knows no component: the scenario's own (its
// assist, the wind's fields, the airspace monitor) come from scenarioComponents() and run before the
// caller's. One tick, in this order (the interfaces: component.hpp):
//
//   control phase (on control ticks)
//     0  components: beforeControl, requestControls   (e.g. pump input events; an assist toggle, a reset)
//     1  sense       sensor.read            the newest cloud, body frame
//     2  field       assist.sense           eq 13 over the reading (stale or failed: no data, no force)
//     3  converter                          eq 14, F_max cap, dead-band, authority limit
//     4  cues        components: afterConverter   a haptic law reads F_rep and writes its cue
//     5  pilot       pilot.sample           lost input: a level hover hold; no pilot (a tripod): nothing
//     6  sum         assist.correct, vehicle::sumCommands   pilot + assist, clamped; no pilot: total = assist
//                                           (what would be added; nothing flies)
//     7  record      the frame, edge events (SOI, cloud, sensor, pilot), assist.record, then components:
//                    afterControl may add their own fields (Frame::extra) and events; components: onFrame;
//                    a component may stop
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
#include "trainer/session/component.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

/// Components that need the session's compiled world (the live view, the video): called once the world is
/// built, before anything flies or is written; the caller owns what it returns (a throw refuses the run).
using WorldComponents =
    std::function<std::vector<SessionComponent*>(const recordings::Scenario&, const World&)>;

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

/// The pilot a session names in its header when nobody flies (the optical-axes run, optical_axes.hpp): replay
/// re-runs it on the tripod.
inline constexpr const char* kNoPilot = "none";

/// A session holding only its header: the scenario and what the pilot (none: kNoPilot) and sensor say.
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

}  // namespace pav::trainer

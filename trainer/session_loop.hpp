// The session loop: fixed physics step, control at its own rate, no clock.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "input/pilot.hpp"
#include "recordings/session.hpp"
#include "trainer/sensor.hpp"
#include "trainer/world.hpp"

namespace pav::trainer {

struct LoopOptions {
  // Hooks of the outer loop, all optional. None of them may feed back into the simulation.
  std::function<void(const recordings::Frame&)> on_frame;  // after each control tick (journal, live view)
  std::function<void(const recordings::Event&)> on_event;
  std::function<bool()> should_stop;  // polled each control tick: true ends the session as "aborted"
  std::function<void(double t_s)> pace;  // interactive sessions wait here for wall time to reach t_s
  std::function<void()> before_control;  // each control tick, just before the pilot samples (fly: the SDL pump)
};

/// Eq 13 over a sensor reading (per-point velocities when it has them); a stale reading is no data: no force.
avoidance::CloudField fieldOf(const avoidance::FieldParams& field, const SensorReading& reading,
                              const Eigen::Vector3d& v_WB_B);

/// The frame fields every loop records about the cloud, its force and the converter's cap.
void recordCloud(recordings::Frame& f, const avoidance::CloudField& cloud, const avoidance::Correction& correction);

/// A change in whether the sensor gives usable data, as an event of the session.
struct SensorChange {
  std::string type, detail;
};
/// Tracks the sensor's state across ticks (usable starts true): `fault` when a capture failed, `sensor_stale`
/// when the newest cloud is too old, `sensor_fresh` when data is usable again; nothing while it stays the same.
std::optional<SensorChange> sensorChange(bool& usable, const SensorReading& reading);

/// A session holding only its header: the scenario and what the pilot and sensor say of themselves.
recordings::Session sessionHeader(const recordings::Scenario& scenario, const input::Pilot& pilot,
                                  const Sensor& sensor);

/// Flies a scenario with the given pilot and sensor over the given world. Same inputs, same bytes.
recordings::Session runSession(const recordings::Scenario& scenario, const World& world, input::Pilot& pilot,
                               Sensor& sensor, const LoopOptions& options = {});

/// Flies a scenario headless with its scripted pilot and the scenario's sensor (makeSensor).
recordings::Session runSession(const recordings::Scenario& scenario, const LoopOptions& options = {});

}  // namespace pav::trainer

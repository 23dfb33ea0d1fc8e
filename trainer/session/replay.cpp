#include "trainer/session/replay.hpp"

#include "input/replay_pilot.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/haptic_cue.hpp"
#include "trainer/session/optical_axes.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sagat_probes.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {
namespace {

/// Re-applies what the pilot did during the recorded session: assist toggles, resets, flight-mode switches
/// and the end, at the ticks their events name.
class RecordedControls final : public SessionComponent {
 public:
  explicit RecordedControls(const std::vector<recordings::Event>& events) {
    namespace ev = recordings::events;
    for (const auto& e : events) {
      if (e.type == ev::kAssistOn || e.type == ev::kAssistOff || e.type == ev::kVehicleReset ||
          e.type == ev::kPilotEnd || e.type == ev::kFlightMode)
        events_.push_back(e);
    }
  }
  void beforeControl(const TickContext& ctx) override { tick_ = ctx.tick; }
  void requestControls(const TickContext& ctx, TickRequests& rq) override {
    namespace ev = recordings::events;
    for (const auto& e : events_) {
      if (e.tick != ctx.tick) continue;
      if (e.type == ev::kAssistOn) rq.assist = true;
      if (e.type == ev::kAssistOff) rq.assist = false;
      if (e.type == ev::kVehicleReset) rq.reset = true;
      input::FlightMode mode{};
      if (input::flightModeFromName(recordings::flightModeOfEvent(e), mode)) rq.flight_mode = mode;
    }
  }
  StopRequest stopRequest() override {
    for (const auto& e : events_)
      if (e.tick == tick_ && e.type == recordings::events::kPilotEnd) return StopRequest::kComplete;
    return StopRequest::kNone;
  }

 private:
  std::vector<recordings::Event> events_;
  std::int64_t tick_ = -1;
};

}  // namespace

std::unique_ptr<input::ReplayPilot> replayPilotFor(const recordings::Session& recorded) {
  std::vector<input::ReplaySample> samples;
  samples.reserve(recorded.frames.size());
  for (const auto& f : recorded.frames) samples.push_back({f.tick, f.pilot, f.pilot_raw, f.pilot_connected});
  return std::make_unique<input::ReplayPilot>(
      std::move(samples),
      input::PilotInfo{recorded.pilot, recorded.input_device_name, recorded.input_device_guid,
                       recorded.input_mapping},
      input::ReplaySource::kCommand);
}

Drift maxDrift(const recordings::Session& recorded, const recordings::Session& reflown) {
  Drift d;
  const auto& a = recorded.frames;
  const auto& b = reflown.frames;
  // Both record every control tick from 0: walk them side by side by tick (a what-if may end earlier).
  for (std::size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    if (a[i].tick < b[j].tick) {
      ++i;
    } else if (b[j].tick < a[i].tick) {
      ++j;
    } else {
      const double dist = (a[i].p_WB - b[j].p_WB).norm();
      if (dist > d.distance_m) d.distance_m = dist, d.t_s = a[i].t_s;
      ++d.frames, ++i, ++j;
    }
  }
  return d;
}

ReplayResult replaySession(const recordings::Session& recorded, const std::vector<std::string>& overrides,
                           const WorldComponents& extra) {
  recordings::Scenario scenario =
      overrides.empty() ? recorded.scenario : recordings::applyOverrides(recorded.scenario, overrides);
  ReplayResult out;
  // An aborted session (Ctrl-C, SIGTERM, a recovered journal) holds frames up to where it stopped: re-fly to
  // that tick, not the scenario's full duration, and compare what was recorded. The state at a tick does not
  // depend on the duration (it only bounds the loop).
  if (recorded.summary.status == "aborted" && !recorded.frames.empty() && recorded.frames.back().tick > 0) {
    out.aborted = true;
    out.aborted_at_s = recorded.frames.back().t_s;
    scenario.duration_s = static_cast<double>(recorded.frames.back().tick) / scenario.physics_hz;
  }
  const World world = buildWorld(scenario);
  const auto sensor =
      makeSensor(scenario, world);  // the header's scenario names the sensor and its parameters
  // The haptic cue is part of the tick: the same law recomputes the recorded cues (no sinks in a replay).
  std::optional<HapticsCue> haptics;
  std::vector<SessionComponent*> components;
  if (scenario.haptics.law != haptics::Law::kOff)
    components.push_back(&haptics.emplace(scenario.haptics, scenario.control_hz));
  RecordedControls controls(recorded.events);
  components.push_back(&controls);
  // The same flight keeps the probes' answers (their events again at their ticks); a what-if asks nothing.
  std::optional<RecordedSagat> sagat;
  if (recorded.sagat && overrides.empty()) components.push_back(&sagat.emplace(*recorded.sagat));
  if (extra) {
    const auto more = extra(scenario, world);
    components.insert(components.end(), more.begin(), more.end());
  }
  if (recorded.pilot == kNoPilot) {
    // A Section VI experiment: the sensor on its tripod, nobody flying; re-run it as `experiment` did.
    out.session = runOpticalAxes(scenario, world, *sensor, components);
  } else {
    const auto pilot = replayPilotFor(recorded);
    // Its flight mode as the header started it: the recorded switches then come back as events.
    input::FlightMode mode{};
    if (input::flightModeFromName(recorded.flight_mode, mode)) pilot->startFlightMode(mode);
    // A session that --end-on-collision ended ("crashed") is re-flown the same way: to its first impact.
    out.session =
        runSession(scenario, world, *pilot, *sensor, components, recorded.summary.status == "crashed");
  }
  out.session.participant = recorded.participant;
  out.session.condition = recorded.condition;
  out.session.overrides = overrides;
  if (!overrides.empty()) return out;  // a what-if is a new flight: the lesson's score was the original's
  // The same flight: the same lesson, scored again from the re-flown frames (a replay --record keeps it).
  out.session.lesson_path = recorded.lesson_path;
  out.session.lesson_json = recorded.lesson_json;
  out.session.sagat = recorded.sagat;
  out.session.tlx = recorded.tlx;
  if (!recorded.lesson_json.empty()) out.session.summary.lesson = recordings::evaluateLesson(out.session);

  const auto& a = recorded.frames;
  const auto& b = out.session.frames;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i, ++out.frames_compared) {
    const std::string diff = recordings::frameDifference(a[i], b[i]);
    if (diff.empty()) continue;
    out.first_divergence = i;
    out.divergence = "frame " + std::to_string(i) + " (tick " + std::to_string(a[i].tick) + ", t " +
                     std::to_string(a[i].t_s) + " s): " + diff;
    return out;
  }
  if (a.size() != b.size()) {
    out.first_divergence = std::min(a.size(), b.size());
    out.divergence =
        "frame count: recorded " + std::to_string(a.size()) + ", replayed " + std::to_string(b.size());
  }
  return out;
}

}  // namespace pav::trainer

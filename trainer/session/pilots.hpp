// Which pilot flies a session: the --pilot option of `pavtrainer fly`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "input/pilot.hpp"
#include "input/sdl_events.hpp"
#include "recordings/analysis/lesson.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

/// What --pilot names: cruise | joystick[:INDEX] | keyboard | script:FILE | replay:SESSION (FILE may be a
/// built-in name). keyboard needs the live view's window (fly --view): its keys come from it.
struct PilotChoice {
  enum class Kind { kCruise, kJoystick, kScript, kReplay, kKeyboard } kind = Kind::kCruise;
  int index = 0;     // joystick
  std::string file;  // script or replay
};

/// Parses --pilot; throws recordings::ConfigError naming the option and value.
PilotChoice parsePilotChoice(const std::string& text);

struct PilotOptions {
  std::vector<std::string> mapping_files;  // SDL mapping databases, loaded in order
  std::string stick_config;  // stick configuration JSON or built-in name, empty: mode-2 defaults
  std::string participant;   // operator scripts: id or index
  // keyboard, joystick: manual | altitude | position (input/flight_mode.hpp); empty: the keyboard altitude,
  // a pad manual.
  std::string flight_mode;
};

/// The flight mode a keyboard or pad starts in: --flight-mode when given (it wins), else the lesson's
/// flight_mode (a novice lesson starts in position mode), else empty (the pilot's default). Other pilots have
/// no modes: the option as given (fly refuses it for them).
std::string startFlightMode(const PilotChoice& choice, const std::string& option,
                            const recordings::LessonSpec* lesson);

/// The route a "waypoints": "route" autopilot flies on a scenario: its airspace.route, else from the start
/// through its gates in order and 20 m on past the last. Throws ConfigError naming file when it has neither.
std::vector<Eigen::Vector3d> scenarioRoute(const recordings::Scenario& scenario, const std::string& file);

/// Builds the pilot for a scenario. A pilot that reads SDL devices subscribes to `pump` (which must outlive
/// it; the caller pumps it before each sample). A script or stick file that is a bare name is a built-in one
/// (trainer/session/assets.hpp). Bad files, an unknown name, device or participant throw ConfigError or
/// std::invalid_argument (exit status 2).
std::unique_ptr<input::Pilot> makePilot(const PilotChoice& choice, const recordings::Scenario& scenario,
                                        const PilotOptions& options, input::SdlEventPump& pump);

/// The same with the seed the simulated participants' seeds are derived from (fly --participant-seed; the
/// 4-argument form uses the scenario's seed).
std::unique_ptr<input::Pilot> makePilot(const PilotChoice& choice, const recordings::Scenario& scenario,
                                        const PilotOptions& options, input::SdlEventPump& pump,
                                        std::uint64_t participant_seed_source);

/// What the header records about a pilot script (docs/session-format.md): the resolved file, its JSON as read
/// and, for an operator script, the participant flown (canonical id, parameters, resolved seed).
void recordPilotProvenance(const PilotChoice& choice, const PilotOptions& options,
                           std::uint64_t participant_seed_source, recordings::Session& header);

/// --condition against what was flown: a label that names the assist or haptics ("assist", "no-assist",
/// "assist_off", "unassisted", "haptics", "nohaptics", ...) must agree with them. Throws ConfigError
/// naming --condition, the label and what was flown; labels naming neither ("A", "day1") pass.
void checkCondition(const std::string& condition, bool assist, const std::string& haptics);

/// The session's one SDL event pump, pumped at stage 0 of each control tick (before the pilot samples), so an
/// SDL pilot sees its hot-plug events and fresh axes, and a window or a haptic device beside it gets its own.
class PumpSdlEvents final : public SessionComponent {
 public:
  explicit PumpSdlEvents(input::SdlEventPump& pump) : pump_(pump) {}
  void beforeControl(const TickContext&) override { pump_.pump(); }

 private:
  input::SdlEventPump& pump_;
};

}  // namespace pav::trainer

#include "trainer/session/pilots.hpp"

#include <cctype>

#include "input/cruise_pilot.hpp"
#include "input/joystick.hpp"
#include "input/keyboard_pilot.hpp"
#include "input/scripted_pilot.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/pilot_script.hpp"
#include "recordings/scenario/airspace_geometry.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/replay.hpp"

namespace pav::trainer {

using recordings::ConfigError;

PilotChoice parsePilotChoice(const std::string& text) {
  PilotChoice c;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : text.substr(colon + 1);
  const auto bad = [&](const std::string& rule) {
    return ConfigError("(command line)", "--pilot", text, rule);
  };
  if (kind == "cruise" && colon == std::string::npos) return c;
  if (kind == "keyboard" && colon == std::string::npos) {
    c.kind = PilotChoice::Kind::kKeyboard;
    return c;
  }
  if (kind == "joystick") {
    c.kind = PilotChoice::Kind::kJoystick;
    if (colon == std::string::npos) return c;
    if (arg.empty() || arg.size() > 6 || arg.find_first_not_of("0123456789") != std::string::npos) {
      throw bad("the device index must be a number >= 0 (pavtrainer devices lists them)");
    }
    c.index = std::stoi(arg);
    return c;
  }
  if (kind == "script" || kind == "replay") {
    if (arg.empty()) throw bad("needs a file: " + kind + ":FILE");
    c.kind = kind == "script" ? PilotChoice::Kind::kScript : PilotChoice::Kind::kReplay;
    c.file = arg;
    return c;
  }
  throw bad("must be cruise, joystick[:INDEX], keyboard, script:FILE or replay:SESSION");
}

std::vector<Eigen::Vector3d> scenarioRoute(const recordings::Scenario& sc, const std::string& file) {
  const auto& a = sc.airspace;
  std::vector<Eigen::Vector3d> route;
  if (!a.route_W.empty()) {
    route = a.route_W;
  } else {
    const auto gates = recordings::gatesInOrder(a);
    if (gates.empty()) {
      throw ConfigError(file, "waypoints", "\"route\"",
                        "scenario " + sc.name + " has no airspace.route and no gates to fly through");
    }
    // From the start through every gate's centre, and on 20 m past the last along its heading.
    route.push_back(sc.initial_position_W);
    for (const auto& g : gates) route.push_back(g.center_W);
    const double h = gates.back().heading_deg * M_PI / 180.0;
    route.push_back(gates.back().center_W + 20.0 * Eigen::Vector3d(std::sin(h), std::cos(h), 0.0));
  }
  return route;
}

std::unique_ptr<input::Pilot> makePilot(const PilotChoice& choice, const recordings::Scenario& sc,
                                        const PilotOptions& options, input::SdlEventPump& pump) {
  return makePilot(choice, sc, options, pump, sc.seed);
}

void recordPilotProvenance(const PilotChoice& choice, const PilotOptions& options, std::uint64_t seed_source,
                           recordings::Session& header) {
  if (choice.kind != PilotChoice::Kind::kScript) return;
  const std::string file = resolveDataFile("--pilot script", choice.file, "pilots");
  header.pilot_script_path = file;
  header.pilot_script_json = recordings::pilotScriptText(file);  // already validated by makePilot
  const auto spec = recordings::loadPilotScript(file);
  if (spec.human && !spec.participants.empty()) {
    header.participant_model = input::resolveParticipant(spec, options.participant, seed_source);
    header.participant = header.participant_model->id;  // "--participant 2" is the participant's id
  }
}

namespace {

// Lower case, letters and digits only: "No-Assist", "no_assist" and "no assist" read alike.
std::string squeezed(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// What a label says about a feature: +1 on, -1 off, 0 nothing. Off words first ("noassist" holds "assist").
int says(const std::string& label, const std::string& word) {
  const std::string l = squeezed(label);
  for (const std::string& off : {"no" + word, "non" + word, "un" + word, "without" + word, word + "off",
                                 word + "soff", word + "edoff", word + "disabled", word + "sdisabled"}) {
    if (l.find(off) != std::string::npos) return -1;
  }
  return l.find(word) != std::string::npos ? 1 : 0;
}

}  // namespace

void checkCondition(const std::string& condition, bool assist, const std::string& haptics) {
  const auto fail = [&](const std::string& rule) {
    throw ConfigError("(command line)", "--condition", condition, rule);
  };
  if (const int a = says(condition, "assist"); a != 0 && (a > 0) != assist) {
    fail(assist ? "says the assist is off, but it is on (give --no-assist, or another label)"
                : "says the assist is on, but it is off (--no-assist or the scenario's assist: false)");
  }
  const bool haptics_on = haptics != "none";
  if (const int h = says(condition, "haptic"); h != 0 && (h > 0) != haptics_on) {
    fail(haptics_on ? "says haptics are off, but the haptic cue \"" + haptics + "\" is on"
                    : "says haptics are on, but no haptic cue is flown");
  }
}

std::string startFlightMode(const PilotChoice& choice, const std::string& option,
                            const recordings::LessonSpec* lesson) {
  const bool modes =
      choice.kind == PilotChoice::Kind::kKeyboard || choice.kind == PilotChoice::Kind::kJoystick;
  return option.empty() && lesson && modes ? lesson->flight_mode : option;
}

std::unique_ptr<input::Pilot> makePilot(const PilotChoice& choice, const recordings::Scenario& sc,
                                        const PilotOptions& options, input::SdlEventPump& pump,
                                        std::uint64_t participant_seed_source) {
  switch (choice.kind) {
    case PilotChoice::Kind::kCruise:
      return std::make_unique<input::CruisePilot>(sc.pilot, sc.vehicle);
    case PilotChoice::Kind::kJoystick: {
      input::JoystickConfig config =
          options.stick_config.empty()
              ? input::modeDefaults(2)
              : recordings::loadStickConfig(resolveDataFile("--stick", options.stick_config, "input"));
      if (!options.flight_mode.empty() &&
          !input::flightModeFromName(options.flight_mode, config.flight_mode)) {
        throw ConfigError("(command line)", "--flight-mode", options.flight_mode,
                          "must be manual (a pad's default), altitude or position");
      }
      return std::make_unique<input::JoystickPilot>(pump, config, choice.index, options.mapping_files,
                                                    sc.vehicle);
    }
    case PilotChoice::Kind::kKeyboard: {
      input::KeyboardConfig config;
      if (!options.flight_mode.empty() && !input::flightModeFromName(options.flight_mode, config.mode)) {
        throw ConfigError("(command line)", "--flight-mode", options.flight_mode,
                          "must be altitude (the keyboard's default), position or manual");
      }
      return std::make_unique<input::KeyboardPilot>(pump, config, sc.vehicle);
    }
    case PilotChoice::Kind::kScript: {
      const std::string file = resolveDataFile("--pilot script", choice.file, "pilots");
      auto spec = recordings::loadPilotScript(file);
      if (spec.autopilot.route_from_scenario) spec.autopilot.waypoints_W = scenarioRoute(sc, file);
      try {
        // --participant labels every session; in an operator script it also picks the simulated participant.
        return input::makeScriptedPilot(
            spec, sc.vehicle, spec.participants.empty() ? "" : options.participant, participant_seed_source);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(file, "", "", e.what());
      }
    }
    case PilotChoice::Kind::kReplay:
      return replayPilotFor(recordings::readSession(choice.file));
  }
  throw ConfigError("(command line)", "--pilot", choice.file, "unknown pilot");
}

}  // namespace pav::trainer

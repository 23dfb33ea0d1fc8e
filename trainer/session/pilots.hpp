// Which pilot flies a session: the --pilot option of `pavtrainer fly`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "input/pilot.hpp"
#include "recordings/scenario.hpp"

namespace pav::trainer {

/// What --pilot names: cruise | joystick[:INDEX] | script:FILE | replay:SESSION.
struct PilotChoice {
  enum class Kind { kCruise, kJoystick, kScript, kReplay } kind = Kind::kCruise;
  int index = 0;     // joystick
  std::string file;  // script or replay
};

/// Parses --pilot; throws recordings::ConfigError naming the option and value.
PilotChoice parsePilotChoice(const std::string& text);

struct PilotOptions {
  std::vector<std::string> mapping_files;  // SDL mapping databases, loaded in order
  std::string stick_config;                // stick configuration JSON, empty: mode-2 defaults
  std::string participant;                 // operator scripts: id or index
};

/// Builds the pilot for a scenario. Bad files, an unknown device or participant throw ConfigError or
/// std::invalid_argument (exit status 2).
std::unique_ptr<input::Pilot> makePilot(const PilotChoice& choice, const recordings::Scenario& scenario,
                                        const PilotOptions& options);

}  // namespace pav::trainer

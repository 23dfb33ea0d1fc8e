// The scenario file format: reading (with validation and --set overrides) and writing a scenario as JSON
// (docs/scenario.md). The types are recordings/scenario/scenario.hpp.
#pragma once

#include <string>
#include <vector>

#include "recordings/scenario/scenario.hpp"

namespace pav::recordings {

/// Checks every value of a scenario, for scenarios built in code as well as read: the ranges of each
/// parameter (the modules' own validate() for field, converter, pilot, matcher and cloud filter), rates that
/// divide, unique obstacle ids, waypoint times strictly increasing, closed looped paths, far beyond near, a
/// start above the ground. Throws std::invalid_argument "FIELD = VALUE: RULE" with the scenario's key path
/// (e.g. "obstacles[1].id = 3: is used by another obstacle"); the file readers turn it into a ConfigError.
/// Here, with the readers, not with the types: the message spells the value as the file does (JSON text) and
/// the ranges are the readers' own rules.
void validate(const Scenario& scenario);

/// Reads and validates a scenario file (validate above). Missing keys keep the defaults of scenario.hpp
/// (the paper's simulation values); unknown keys, wrong types, out-of-range
/// or non-finite values throw ConfigError naming file, field and value.
Scenario loadScenario(const std::string& path);

/// The scenario with "path.to.key=value" overrides applied (value read as JSON, else as a string), then
/// validated like a file: an unknown key or a bad value throws ConfigError naming the override.
Scenario applyOverrides(const Scenario& scenario, const std::vector<std::string>& overrides);

/// The fully resolved scenario as JSON text (what a session header holds).
std::string scenarioJson(const Scenario& scenario);
/// The assist's mode as the scenario file names it ("paper", "improved", ...: `assist.mode`, "paper" for the
/// short form), whether or not the assist is on: the factor analyze and the session header record.
std::string assistModeName(const Scenario& scenario);

}  // namespace pav::recordings

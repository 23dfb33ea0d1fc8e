// Pilot scripts (assets/pilots/*.json) and stick configurations, read into
// the plain structs input/ consumes. Formats: docs/input.md. Every error is a
// ConfigError naming the file, the field and the value.
#pragma once

#include <string>

#include "input/joystick.hpp"
#include "input/scripted_pilot.hpp"

namespace pav::recordings {

/// Reads and validates a pilot script: a timeline, autopilot, careless or operator script.
input::ScriptSpec loadPilotScript(const std::string& path);

/// Reads a stick configuration (mode, axis assignment, inversion, deadzone, expo, throttle, calibration).
/// Missing keys keep the defaults of the chosen mode.
input::JoystickConfig loadStickConfig(const std::string& path);

/// A pilot script file's JSON as one compact line, keys sorted (what a session header records of the script
/// flown). Read with the files' bounds (nesting, duplicate keys); not validated (loadPilotScript does).
std::string pilotScriptText(const std::string& path);

}  // namespace pav::recordings

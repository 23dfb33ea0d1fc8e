// Internal to recordings: the JSON pieces a session file and a journal share (defined in
// recordings/session/*.cpp, which read and write that format).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "recordings/session/session.hpp"

namespace pav::recordings::detail {

nlohmann::json headerJson(const Session& s);
std::string frameLine(const Frame& f);  // one line, no newline
std::string eventLine(const Event& e);

/// Parsing back; `where` names the place for errors ("frames[12]", "line 40").
/// Frames and events come from ordered JSON, which keeps the order of a frame's extra fields.
Frame frameFromJson(const nlohmann::ordered_json& j, const std::string& file, const std::string& where);
Event eventFromJson(const nlohmann::ordered_json& j, const std::string& file, const std::string& where);
/// Header fields into s (scenario included). Checks format and version.
void headerFromJson(const nlohmann::json& j, const std::string& file, const std::string& where, Session& s);
/// A session's tlx block (checkTlx's rules, and raw / weighted the scores of the answers).
Tlx tlxFromJson(const nlohmann::json& j, const std::string& file, const std::string& where);
/// A session's sagat block (checkSagat's rules; each item's "correct" and the "score" those of the answers).
Sagat sagatFromJson(const nlohmann::json& j, const std::string& file, const std::string& where);
/// Frames as the runner writes them: tick >= 0 and strictly increasing, t = tick / physics_hz (to rounding).
void checkFrameOrder(const Frame* prev, const Frame& f, const Scenario& sc, const std::string& file,
                     const std::string& where);

}  // namespace pav::recordings::detail

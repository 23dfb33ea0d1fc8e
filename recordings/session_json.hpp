// Internal to recordings: the JSON pieces a session file and a journal share.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "recordings/session.hpp"

namespace pav::recordings::detail {

nlohmann::json headerJson(const Session& s);
std::string frameLine(const Frame& f);  // one line, no newline
std::string eventLine(const Event& e);

/// Parsing back; `where` names the place for errors ("frames[12]", "line 40").
Frame frameFromJson(const nlohmann::json& j, const std::string& file, const std::string& where);
Event eventFromJson(const nlohmann::json& j, const std::string& file, const std::string& where);
/// Header fields into s (scenario included). Checks format and version.
void headerFromJson(const nlohmann::json& j, const std::string& file, const std::string& where, Session& s);

}  // namespace pav::recordings::detail

// Several sessions on shared axes (`pavtrainer plot A.json B.json ... --out DIR`, `pavtrainer sweep`): the
// engineer's comparison of a what-if against its baseline, each session labelled by what differs between
// their headers.
#pragma once

#include <string>
#include <vector>

#include "recordings/session/session.hpp"

namespace pav::trainer {

/// One label per session: the scenario keys whose values differ between the sessions (the resolved scenario
/// of each header, flattened: "field.mu=10", "assist.mode=improved", "seed=2"), then the pilot, haptics and
/// participant when they differ; at most four, then "+N more". "session K" when nothing differs.
std::vector<std::string> sessionLabels(const std::vector<recordings::Session>& sessions);

/// overlay-flight.png (eq 13's force along x, total pitch and thrust, clearance, x and z over t, a colour per
/// session, impacts as lines in its colour), overlay-trajectory-top.png and overlay-trajectory-side.png (the
/// paths over the first session's static obstacles, starts and impacts marked). Titles name the scenarios,
/// the assist (and its mode) and the what-if. Returns the files written.
std::vector<std::string> writeOverlayFigures(const std::vector<recordings::Session>& sessions,
                                             const std::vector<std::string>& labels, const std::string& dir);

}  // namespace pav::trainer

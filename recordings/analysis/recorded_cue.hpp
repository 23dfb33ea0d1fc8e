// The haptic cue a session recorded in its frames (recordings/session/extra_fields.hpp, haptic_fields), read
// back for the analysis.
#pragma once

#include <optional>

#include "haptics/law.hpp"
#include "recordings/session/session.hpp"

namespace pav::recordings {

/// The recorded cue of a frame, if it has one (a session flown with a haptic law).
std::optional<haptics::Cue> recordedCue(const Frame& f);

}  // namespace pav::recordings

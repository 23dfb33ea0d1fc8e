// Whole-file writes that never leave a partial file behind.
#pragma once

#include <string>
#include <string_view>

namespace pav::recordings {

/// Writes text to path via a temporary file in the same folder, fsync and
/// rename. Throws std::runtime_error naming the path; leaves no temporary.
void writeFileAtomically(const std::string& path, std::string_view text);

}  // namespace pav::recordings

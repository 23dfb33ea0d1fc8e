// The version and commit of this binary. Both are defined in a file the build writes
// (cmake/pav_version.cmake) at every build, so a session records the commit of the binary that ran, not of
// the last configure.
#pragma once

namespace pav::trainer {
extern const char* const kVersion;  // the project's version, e.g. "0.1.0"
extern const char* const
    kCommit;  // 12 hex digits of the commit, "-dirty" if tracked files differed; else "unknown"
}  // namespace pav::trainer

// A session read back whole with its summary recomputed from the frames (metrics, debrief, lesson), from its
// file or from the journal a crash left. The file formats themselves: recordings/session/.
#pragma once

#include <cstddef>
#include <string>

#include "recordings/session/journal.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"

namespace pav::recordings {

/// Reads a session file of format version 1. A truncated, malformed or
/// unknown-version file throws ConfigError naming the file and where.
/// Holds every frame: for a long session prefer the streaming reader (session_io.hpp).
Session readSession(const std::string& path);

/// What recoverJournal found.
struct Recovery {
  Session session;        // status "aborted", summary recomputed from the frames
  std::size_t lines = 0;  // lines read, header included
  bool torn_last_line = false;
  std::string torn_detail;  // why the last line was dropped
};

/// Rebuilds a session from a journal left by a crash. A torn last line is dropped and reported; anything
/// else that is not a journal throws ConfigError naming the file and line.
Recovery recoverJournal(const std::string& path);

/// The same, written straight to a session file at output (atomically, SessionWriter) in one pass over the
/// journal: memory does not grow with its length. The returned session holds the header, events and summary,
/// not the frames (frames says how many).
struct RecoveryWritten {
  Session session;  // without frames
  std::size_t frames = 0, lines = 0;
  bool torn_last_line = false;
  std::string torn_detail;
};
RecoveryWritten recoverJournalTo(const std::string& path, const std::string& output);

}  // namespace pav::recordings

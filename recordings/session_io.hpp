// Reading sessions back, and the crash-safe journal a session in progress
// writes beside its file (docs/session-format.md).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include "recordings/session.hpp"

namespace pav::recordings {

/// Reads a session file of format version 1. A truncated, malformed or
/// unknown-version file throws ConfigError naming the file and where.
Session readSession(const std::string& path);

/// JSON lines: a header line, then one line per frame or event. Lines are
/// written to the file (surviving a crash of the process) at least every
/// 0.5 s of simulated time, and fdatasync'ed (surviving power loss) when
/// 0.5 s of wall time has passed since the last sync, and at close.
class Journal {
 public:
  /// Creates (truncates) path and writes the header line of session, synced.
  Journal(const std::string& path, const Session& session);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  void frame(const Frame& f);
  void event(const Event& e);
  /// Writes what is buffered; with sync, also fdatasync.
  void flush(bool sync);
  /// Flushes, syncs and deletes the journal: the finished session file supersedes it.
  void finishAndRemove();
  const std::string& path() const { return path_; }

 private:
  void maybeFlush(double t_s);
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
  double last_flush_t_s_ = 0.0;
  std::chrono::steady_clock::time_point last_sync_;  // wall clock: I/O policy only, never the simulation
};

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

}  // namespace pav::recordings

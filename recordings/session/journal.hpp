// The crash-safe journal a session in progress writes beside its file, and reading it back line by line
// (docs/session-format.md).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

#include "recordings/session/session.hpp"

namespace pav::recordings {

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

/// What a journal holds, line by line (readJournal).
class JournalVisitor {
 public:
  virtual void header(const Session& header) = 0;
  virtual void frame(const Frame& f) = 0;
  virtual void event(const Event& e) = 0;

 protected:
  ~JournalVisitor() = default;
};

struct JournalRead {
  std::size_t lines = 0;  // header included
  bool torn_last_line = false;
  std::string torn_detail;
};

/// Reads a journal one line in memory at a time, frames checked in order against the header's rates. A torn
/// last line is dropped and reported; anything else that is not a journal throws ConfigError naming the file
/// and line.
JournalRead readJournal(const std::string& path, JournalVisitor& visitor);

}  // namespace pav::recordings

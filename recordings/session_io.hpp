// Reading sessions back, and the crash-safe journal a session in progress
// writes beside its file (docs/session-format.md).
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "recordings/json_flat.hpp"
#include "recordings/session.hpp"

namespace pav::recordings {

/// Reads a session file of format version 1. A truncated, malformed or
/// unknown-version file throws ConfigError naming the file and where.
/// Holds every frame: for a long session prefer the streaming reader below.
Session readSession(const std::string& path);

/// What the streaming reader hands over, in file order.
class SessionVisitor {
 public:
  virtual ~SessionVisitor() = default;
  /// The header: a Session without frames, events and summary. Before any frame or event.
  virtual void header(const Session& header) = 0;
  /// Each frame, checked (fields, and its order after the frame before).
  virtual void frame(const Frame& f) = 0;
  virtual void event(const Event& e) = 0;
  /// The summary's status ("completed", "aborted"); the rest of the summary is recomputed by readers.
  virtual void status(const std::string&) {}
  /// The summary as the file holds it, every leaf (json_flat.hpp: "lesson.passed", "metrics.bounces"): what a
  /// reader shows without recomputing it, such as a lesson's result. After the summary is read (the frames
  /// and events may follow it in a file with keys in another order).
  virtual void summaryLeaves(const std::vector<FlatLeaf>&) {}
};

/// Reads a session file in one pass, one frame at a time (a SAX parse: memory does not grow with the
/// session's length), with readSession's checks and json_read's bounds (nesting, duplicate keys). Frames are
/// checked against the header's rates: when the header comes after them (keys sorted by another tool), the
/// file is read twice, first for the header. Errors are ConfigError naming the file and where; what was
/// handed over before an error is not taken back (write outputs atomically).
void readSession(const std::string& path, SessionVisitor& visitor);

/// Writes the session file at path from the journal of the same session: its frames as the journal holds
/// them (copied, not re-formatted: the bytes writeSession gives), the header, events and summary from
/// session (its frames are not read). Memory does not grow with the session's length. Throws
/// std::runtime_error, nothing written, if the journal holds another number of frames than expected_frames
/// or a line that is not a journal line.
void writeSessionFromJournal(const Session& session, const std::string& journal_path, const std::string& path,
                             std::size_t expected_frames);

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

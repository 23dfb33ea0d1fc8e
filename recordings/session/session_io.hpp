// Reading session files back (docs/session-format.md): the streaming reader and the whole file; a session
// file from its journal. The journal itself: journal.hpp; a session with its summary recomputed:
// recordings/analysis/session_read.hpp.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "recordings/json/json_flat.hpp"
#include "recordings/session/session.hpp"

namespace pav::recordings {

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
  /// The NASA-TLX block (checked), when the session has one; before the summary.
  virtual void tlx(const Tlx&) {}
  /// The SAGAT block (checked), when the session has one; before the tlx block and the summary.
  virtual void sagat(const Sagat&) {}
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

/// Reads a whole session file of format version 1 (the streaming reader's checks): the header, every frame
/// and event, and in summary only the status the file holds (empty if none); the rest of the summary is not
/// computed here (recordings/analysis/session_read.hpp's readSession recomputes it). Holds every frame.
Session readSessionRecords(const std::string& path);

}  // namespace pav::recordings

// Whole-file writes that never leave a partial file behind.
#pragma once

#include <string>
#include <string_view>

namespace pav::recordings {

/// Removes the temporary files PATH.tmp.PID that processes no longer running left beside path (killed while
/// writing it: kill -9 cannot be caught). Every AtomicFileWriter does this when it starts.
void removeStaleTemporaries(const std::string& path);

/// From now on SIGINT, SIGTERM and SIGHUP remove the temporary file of every AtomicFileWriter alive, then end
/// the process as the signal would (status 128 + signal): for commands that install no handler of their own
/// (recover, whose assembly of a long journal takes seconds).
void removeTemporariesOnSignals();

/// Writes text to path via a temporary file in the same folder, fsync and
/// rename. Throws std::runtime_error naming the path; leaves no temporary.
void writeFileAtomically(const std::string& path, std::string_view text);

/// The same in pieces, for a file too big to hold in memory (a long session): write() appends to the
/// temporary file, commit() syncs it and renames it over path. Destroyed without commit() (an error, an
/// exception on the way), the temporary file is removed and path is untouched.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path);  // creates the temporary file; throws std::runtime_error
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view text);
  void commit();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::string path_, tmp_;
  int fd_ = -1;
  int slot_ = -1;  // in the table the signal handler of removeTemporariesOnSignals reads
  bool committed_ = false;
};

}  // namespace pav::recordings

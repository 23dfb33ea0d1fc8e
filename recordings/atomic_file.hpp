// Whole-file writes that never leave a partial file behind.
#pragma once

#include <string>
#include <string_view>

namespace pav::recordings {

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
  bool committed_ = false;
};

}  // namespace pav::recordings

// Session files plain or zstd-compressed (docs/session-format.md, "Compressed sessions"): a writer compresses
// when the name ends in .zst (OUT.json.zst); every reader takes either, told by the file's first bytes (the
// zstd magic number), not by its name. Both stream: a long session is never held whole in memory.
#pragma once

#include <cstddef>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

namespace pav::recordings {

class AtomicFileWriter;

/// Whether a session written to path is compressed: its name ends in .zst.
bool compressedName(const std::string& path);

/// Whether a file name is a session file's: NAME.json or NAME.json.zst (the folder scans: progress, report).
bool sessionFileName(const std::string& name);

/// Whether the file at path begins with the zstd frame's magic number, the bytes 28 B5 2F FD (false when
/// unreadable).
bool isZstdFile(const std::string& path);

/// A session file's text, plain or zstd (told by its first bytes), as an input stream that decompresses as
/// it is read. Throws ConfigError when the file cannot be opened; a truncated or corrupt zstd stream throws
/// ConfigError naming the file from the stream buffer's reads (rdbuf()->sbumpc(), sgetn: the SAX parser's).
class SessionText {
 public:
  explicit SessionText(const std::string& path);
  ~SessionText();
  SessionText(const SessionText&) = delete;
  SessionText& operator=(const SessionText&) = delete;

  std::istream& stream();
  bool compressed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The first `bytes` bytes of a session file's text (fewer when it is shorter; empty when it cannot be
/// opened). Throws ConfigError on a corrupt zstd stream.
std::string sessionTextHead(const std::string& path, std::size_t bytes);

/// The last `bytes` bytes of a session file's text (fewer when it is shorter; empty when it cannot be
/// opened): a plain file's by seeking, a compressed one's from its last zstd frame when SessionFileWriter
/// marked where that frame starts (the summary: a few KB), else by decompressing the whole file. Throws
/// ConfigError on a corrupt zstd stream.
std::string sessionTextTail(const std::string& path, std::size_t bytes);

/// An AtomicFileWriter (nothing half-written: a temporary file and rename) that compresses with zstd when
/// compressedName(path), streaming (ZSTD_compressStream2: memory does not grow with the file). A compressed
/// file is its zstd frames, then a skippable frame naming where the last one starts (sessionTextTail); the
/// zstd tool decompresses it to exactly the bytes a plain file holds.
class SessionFileWriter {
 public:
  explicit SessionFileWriter(std::string path);  // throws std::runtime_error naming the path
  ~SessionFileWriter();
  SessionFileWriter(const SessionFileWriter&) = delete;
  SessionFileWriter& operator=(const SessionFileWriter&) = delete;

  void write(std::string_view text);
  /// Compressed: ends the zstd frame and starts another, so what follows can be read without what came
  /// before (the summary, sessionTextTail). Plain: nothing.
  void newFrame();
  void commit();
  const std::string& path() const;

 private:
  struct Zstd;
  std::unique_ptr<AtomicFileWriter> file_;
  std::unique_ptr<Zstd> zstd_;  // null: plain
};

}  // namespace pav::recordings

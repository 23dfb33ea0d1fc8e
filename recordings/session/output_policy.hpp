// The one file policy of every command that writes: what may be written where. Checked before any work, so a
// refused output costs nothing and a long run never ends by destroying an earlier result.
#pragma once

#include <string>
#include <vector>

namespace pav::recordings {

/// What an output is: derived files (CSV, PNG, tables) are replaced freely; a session is a person's flight
/// and is kept unless the user says --overwrite; a session written while flying has a journal beside it
/// (PATH.journal).
enum class OutputKind { kDerived, kSession, kSessionWithJournal };

struct OutputFile {
  std::string option;  // "--record", "--csv", ... (named in the message)
  std::string path;    // empty: not requested, skipped
  OutputKind kind = OutputKind::kDerived;
};

/// Throws ConfigError (exit 2), nothing written, when an output
///  - lies in a folder that does not exist, or is a folder;
///  - exists and is not a regular file (device, fifo, socket): the atomic writer would rename over it;
///  - is the same file as an input of the command or as another output (std::filesystem::equivalent when both
///    exist, else the weakly canonical paths);
///  - is a session that exists, unless overwrite;
///  - is a flown session whose PATH.journal exists (a crash left it: `pavtrainer recover PATH.journal`),
///  unless
///    overwrite, which discards that journal.
void checkOutputs(const std::vector<std::string>& inputs, const std::vector<OutputFile>& outputs,
                  bool overwrite);

/// Throws ConfigError unless path names a regular file (following symlinks): a missing path, a folder, a
/// device or a fifo is refused with its kind named, before a reader sees it.
void checkInputFile(const std::string& option, const std::string& path);

/// Whether a running process writes the journal at path: every Journal holds an exclusive lock (flock) on its
/// file while it lives. Such a journal is another process's live flight: not to be removed, recovered or
/// overwritten.
bool journalInUse(const std::string& path);

/// Throws std::runtime_error if path exists (not following a final symlink) and is not a regular file or a
/// symlink: the last guard of the writers, which replace their target by rename.
void requireReplaceable(const std::string& path);

}  // namespace pav::recordings

// What the command-line tests share: the real executable (PAV_TRAINER_EXE) run in a folder, its standard
// output and error captured apart, SOURCE_DATE_EPOCH fixed (the header's created_utc: the same bytes from
// every run), killed after a time limit (a hang fails the test instead of stalling it); a file's bytes.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pav::test {

struct CliRun {
  int status = -1;  // the exit status (timeout's 137 when it was killed)
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::stringstream s;
  s << std::ifstream(path, std::ios::binary).rdbuf();
  return s.str();
}

/// A session file's text: a compressed one (NAME.json.zst, batch's cells) decompressed by the zstd tool (an
/// independent decoder), a plain one as it is.
inline std::string sessionText(const std::filesystem::path& path) {
  if (path.extension() != ".zst") return slurp(path);
  const auto out = std::filesystem::path(path.string() + ".by-zstd." + std::to_string(::getpid()));
  const std::string cmd = "zstd -q -d -f -c '" + path.string() + "' > '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(cmd + ": failed");
  std::string text = slurp(out);
  std::filesystem::remove(out);
  return text;
}

/// PREFIX.PID in the temporary folder, emptied and made the first time this process asks for it (ctest runs a
/// file's cases in processes side by side: each has its own).
inline std::filesystem::path processFolder(const std::string& prefix) {
  static std::set<std::string> made;
  const auto p = std::filesystem::temp_directory_path() / (prefix + "." + std::to_string(::getpid()));
  if (made.insert(prefix).second) {
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
  }
  return p;
}

/// A word for sh: what a test passes to std::system (not the code under test), in single quotes.
inline std::string shellWord(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// `pavtrainer ARGS` (words for sh) with folder as the working directory; env: env(1)'s words for the run
/// (-u VAR, VAR=VALUE), after SOURCE_DATE_EPOCH. The output goes through files in folder, one pair per call
/// (ctest runs a file's cases in processes side by side).
inline CliRun runCli(const std::filesystem::path& folder, const std::string& args,
                     const std::string& env = "", int timeout_s = 300) {
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "." + std::to_string(++calls);
  const auto out = folder / ("stdout." + tag), err = folder / ("stderr." + tag);
  const int rc =
      std::system(("cd " + shellWord(folder.string()) + " && env SOURCE_DATE_EPOCH=1765000000 env " + env +
                   " timeout -s KILL " + std::to_string(timeout_s) + " " + PAV_TRAINER_EXE + " " + args +
                   " >" + shellWord(out.string()) + " 2>" + shellWord(err.string()))
                      .c_str());
  CliRun r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// The rows of a listing (`pavtrainer scenarios`, `pavtrainer lessons`): each line after the header, split at
/// white space, blank lines left out. Throws when the command fails.
inline std::vector<std::vector<std::string>> listingRows(const std::filesystem::path& folder,
                                                         const std::string& args) {
  const auto r = runCli(folder, args);
  if (r.status != 0)
    throw std::runtime_error("pavtrainer " + args + ": exit " + std::to_string(r.status) + ": " + r.err);
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);  // the header
  std::vector<std::vector<std::string>> rows;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::vector<std::string> row;
    for (std::string w; words >> w;) row.push_back(w);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

}  // namespace pav::test

#include "recordings/session/output_policy.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {
namespace {

namespace fs = std::filesystem;

bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool eq = fs::equivalent(a, b, ec);
    if (!ec) return eq;
  }
  const auto ca = fs::weakly_canonical(a, ec);
  if (ec) return a == b;
  const auto cb = fs::weakly_canonical(b, ec);
  if (ec) return a == b;
  return ca == cb;
}

std::string kindOf(const fs::file_status& s) {
  switch (s.type()) {
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a fifo";
    case fs::file_type::socket:
      return "a socket";
    case fs::file_type::directory:
      return "a folder";
    default:
      return "not a regular file";
  }
}

void checkOne(const std::vector<std::string>& inputs, const OutputFile& o, const std::string& path) {
  const auto dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw ConfigError(path, o.option, path, "its folder " + dir.string() + " does not exist");
  }
  const auto st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw ConfigError(path, o.option, path,
                      "is " + kindOf(st) + ", not a regular file: nothing is written over it");
  }
  // Can a file be made there at all (read-only folder, /proc)? Ask now, not after an hour of flying.
  const std::string probe =
      (dir.empty() ? fs::path(".") : dir).string() + "/.pavtrainer-probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw ConfigError(path, o.option, path,
                      "cannot create a file in " + (dir.empty() ? std::string(".") : dir.string()) + ": " +
                          std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  for (const auto& in : inputs) {
    if (!in.empty() && sameFile(in, path)) {
      throw ConfigError(
          path, o.option, path,
          "is also an input of this command (" + in + "): it would be replaced; give another path");
    }
  }
}

}  // namespace

void checkOutputs(const std::vector<std::string>& inputs, const std::vector<OutputFile>& outputs,
                  bool overwrite) {
  std::vector<std::string> taken;  // outputs so far: two outputs on one path would overwrite each other
  for (const auto& o : outputs) {
    if (o.path.empty()) continue;
    checkOne(inputs, o, o.path);
    for (const auto& t : taken) {
      if (sameFile(t, o.path)) {
        throw ConfigError(o.path, o.option, o.path,
                          "is also another output of this command; give another path");
      }
    }
    taken.push_back(o.path);
    std::error_code ec;
    if (o.kind != OutputKind::kDerived && fs::exists(o.path, ec) && !overwrite) {
      throw ConfigError(
          o.path, o.option, o.path,
          "exists already; nothing was overwritten (give --overwrite to replace it, or another path)");
    }
    if (o.kind == OutputKind::kSessionWithJournal) {
      const std::string journal = o.path + ".journal";
      checkOne(inputs, {o.option + " (its journal)", journal, o.kind}, journal);
      if (journalInUse(journal)) {
        throw ConfigError(o.path, o.option, o.path,
                          journal +
                              " is being written by a running process (a flight recording there now): "
                              "nothing was touched; record elsewhere, or wait for it to end");
      }
      if (fs::exists(journal, ec) && !overwrite) {
        throw ConfigError(o.path, o.option, o.path,
                          journal +
                              " exists: a session that did not finish left it; run `pavtrainer recover " +
                              journal + "` first (or give --overwrite to discard it)");
      }
      taken.push_back(journal);
    }
  }
}

bool journalInUse(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  return locked;
}

void checkInputFile(const std::string& option, const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw ConfigError(path, option, path, "does not exist");
  if (!fs::is_regular_file(st)) throw ConfigError(path, option, path, "is " + kindOf(st) + ", not a file");
}

void requireReplaceable(const std::string& path) {
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_regular_file(st) && !fs::is_symlink(st)) {
    throw std::runtime_error(path + ": is " + kindOf(st) +
                             ", not a regular file: nothing is written over it");
  }
}

}  // namespace pav::recordings

#include "trainer/study/results_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/session_io.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;

namespace {

std::string studyJson(const BatchStudy& b) {
  recordings::StudyFileContent c;
  c.kind = b.kind;
  c.name = b.name;
  c.experiment_hash = b.hash;
  c.experiment_path = b.source;
  c.created_utc = wallUtc();
  c.experiment_canonical = b.canonical;
  c.cells = b.cells;
  return recordings::studyFileJson(c);
}

// The folder of another study, or of no study (what cells starting at the same moment may have made already
// does not count: the array's tasks race to make the folder), is refused.
void checkFolderIsOurs(const BatchStudy& b, const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  const fs::path marker = d / "study.json";
  if (fs::exists(marker, ec)) {
    const auto seen = recordings::readStudyFolder(dir);
    if (seen.experiment_hash != b.hash) {
      throw ConfigError(marker.string(), "experiment_hash", seen.experiment_hash,
                        "this results folder holds another experiment (\"" + seen.name + "\"; given: \"" +
                            b.name + "\", hash " + b.hash +
                            "): nothing was run or overwritten; use another --out");
    }
    return;
  }
  const auto ours = [](const std::string& n) {
    return n.rfind(".study.json.", 0) == 0 || n.rfind("study.sqlite", 0) == 0 || n == "sessions" ||
           n == "pilots" || n == "safety" || n == "logs";
  };
  bool foreign = false;
  if (fs::is_directory(d, ec))
    for (const auto& e : fs::directory_iterator(d, ec))
      foreign = foreign || !ours(e.path().filename().string());
  if (foreign) {
    throw ConfigError("(command line)", "--out", dir,
                      "is a folder with files but no study.json: not a results folder; nothing was written");
  }
}

// The header of a session, without reading its frames.
struct HeaderSeen {};
struct HeaderReader final : recordings::SessionVisitor {
  void header(const recordings::Session& h) override {
    session = h;
    throw HeaderSeen{};
  }
  void frame(const recordings::Frame&) override {}
  void event(const recordings::Event&) override {}
  recordings::Session session;
};

// Reads a whole session for its checks (readSession's: every frame, the summary), keeping nothing.
struct SessionCheck final : recordings::SessionVisitor {
  void header(const recordings::Session&) override {}
  void frame(const recordings::Frame&) override {}
  void event(const recordings::Event&) override {}
};

// A safety cell's result file: its hash line (*seen), and whether it is complete for config_hash.
Existing existingSafetyResult(const std::string& path, const std::string& config_hash, std::string* seen,
                              std::string* damage) {
  const std::string text = fileBytes(path);
  *seen = text.substr(0, text.find('\n'));
  if (*seen != config_hash) return Existing::kNone;
  // The hash line, one result line, a newline: what writeFileAtomically wrote.
  const auto second = text.find('\n', seen->size() + 1);
  if (second == std::string::npos || second + 1 != text.size() || second == seen->size() + 1) {
    if (damage) *damage = "not a complete result (a hash line and a result line)";
    return Existing::kDamaged;
  }
  return Existing::kSame;
}

// An experiment cell's session: its header's config hash (*seen), and whether it reads whole.
Existing existingSession(const std::string& path, const std::string& config_hash, std::string* seen,
                         std::string* damage) {
  const auto damaged = [&](const ConfigError& e) {
    if (damage) *damage = e.what();
    return Existing::kDamaged;
  };
  HeaderReader r;
  try {
    recordings::readSession(path, r);
  } catch (const HeaderSeen&) {
  } catch (const ConfigError& e) {
    return damaged(e);
  }
  *seen = r.session.study ? r.session.study->config_hash : std::string("(none)");
  if (*seen != config_hash) return Existing::kNone;
  SessionCheck check;
  try {
    recordings::readSession(path, check);
  } catch (const ConfigError& e) {
    return damaged(e);
  }
  return Existing::kSame;
}

// The first of P.damaged, P.damaged.1, ... that is not there.
std::string asideSuffix(const fs::path& p) {
  std::error_code ec;
  std::string suffix = ".damaged";
  for (int k = 1; fs::exists(p.string() + suffix, ec) || fs::is_symlink(p.string() + suffix, ec); ++k)
    suffix = ".damaged." + std::to_string(k);
  return suffix;
}

}  // namespace

std::string wallUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

void prepareFolder(const BatchStudy& b, const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  const fs::path marker = d / "study.json";
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw ConfigError("(command line)", "--out", dir, "is not a folder");
  const bool made = fs::exists(marker, ec);
  const std::string text = made ? std::string() : studyJson(b);  // a path JSON cannot hold: refused first
  checkFolderIsOurs(b, dir);
  if (made) return;
  // Created once, by whichever cell comes first: link() of a complete temporary file fails if another did.
  const std::string tmp = (d / (".study.json." + std::to_string(getpid()))).string();
  try {
    fs::create_directories(d);
    recordings::writeFileAtomically(tmp, text);
  } catch (const std::exception& e) {  // a read-only or full file system: bad input, as fly --record says
    throw ConfigError("(command line)", "--out", dir,
                      std::string("cannot be made a results folder: ") + e.what() + "; nothing was run");
  }
  const int rc = link(tmp.c_str(), marker.c_str());
  const int err = errno;
  fs::remove(tmp, ec);
  if (rc != 0 && err != EEXIST) throw std::runtime_error(marker.string() + ": " + std::strerror(err));
  if (rc != 0) prepareFolder(b, dir);  // another cell made it first: check it is ours
}

Existing existingResult(const std::string& dir, const std::string& rel, const std::string& config_hash,
                        StudyKind kind, std::string* damage) {
  const std::string path = (fs::path(dir) / rel).string();
  std::error_code ec;
  if (!fs::exists(path, ec) && !fs::is_symlink(path, ec)) return Existing::kNone;
  std::string seen;
  const bool safety = kind == StudyKind::kSafety;
  const Existing e = safety ? existingSafetyResult(path, config_hash, &seen, damage)
                            : existingSession(path, config_hash, &seen, damage);
  if (e != Existing::kNone) return e;
  throw ConfigError(
      path, safety ? "line 1 (config hash)" : "header.study.config_hash", seen,
      "was made with another configuration of this cell (" + config_hash +
          " now: a scenario or pilot file changed?); nothing was overwritten (move it away to re-run)");
}

void setDamagedAside(const std::string& dir, const std::string& rel, const std::string& why) {
  const fs::path from = fs::path(dir) / rel;
  const fs::path to = from.string() + asideSuffix(from);
  fs::rename(from, to);
  std::fprintf(stderr, "pavtrainer: %s: %s; kept as %s, the cell is flown again\n", from.string().c_str(),
               why.c_str(), to.filename().string().c_str());
}

void removeLeftovers(const std::string& dir, const std::string& rel, pid_t pid) {
  std::error_code ec;
  const fs::path p = fs::path(dir) / rel;
  fs::remove(p.string() + ".journal", ec);
  fs::remove(p.string() + ".tmp." + std::to_string(pid), ec);
}

std::unique_ptr<StudyIndex> openIndex(const BatchStudy& b, const std::string& dir, bool verify) {
  const std::string path = (fs::path(dir) / "study.sqlite").string();
  const std::map<std::string, std::string> meta = {
      {"format", "pavtrainer-study"}, {"format_version", "1"},           {"kind", b.kind}, {"name", b.name},
      {"experiment_hash", b.hash},    {"cells", std::to_string(b.cells)}};
  try {
    return std::make_unique<StudyIndex>(path, meta, verify);
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "(the study index)", "(unusable)",
                      std::string(e.what()) +
                          ": nothing was run. The sessions in sessions/ are the results (pavtrainer analyze "
                          "DIR reads them); move the index away (mv study.sqlite study.sqlite.bad) and run "
                          "again to start a new one, or make the folder writable");
  }
}

std::string setIndexAside(const std::string& dir) {
  const fs::path db = fs::path(dir) / "study.sqlite";
  std::error_code ec;
  const std::string suffix = asideSuffix(db);
  fs::rename(db, db.string() + suffix);
  for (const char* part : {"-wal", "-shm"})
    if (fs::exists(db.string() + part, ec)) fs::rename(db.string() + part, db.string() + suffix + part, ec);
  return db.filename().string() + suffix;
}

}  // namespace pav::study

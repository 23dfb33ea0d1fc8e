#include "recordings/session/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "recordings/json/detail/json_read.hpp"
#include "recordings/json/detail/session_json.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/output_policy.hpp"

namespace pav::recordings {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace {
constexpr const char* kJournalFormat = "pavtrainer-journal";
constexpr double kFlushEvery_s = 0.5;

void writeAll(int fd, const std::string& data, const std::string& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(path + ": journal write failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}
}  // namespace

Journal::Journal(const std::string& path, const Session& session) : path_(path) {
  requireReplaceable(path);
  // Locked for as long as this journal lives (journalInUse): truncated only once the lock is ours, so a
  // second process flying the same session (a requeued array task) never empties a live journal.
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create the journal: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 || ::ftruncate(fd_, 0) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(
        path + (err == EWOULDBLOCK ? std::string(": is being written by another running process: "
                                                 "not touched")
                                   : ": cannot create the journal: " + std::string(std::strerror(err))));
  }
  buffer_ =
      json{{"journal", kJournalFormat}, {"version", 1}, {"header", detail::headerJson(session)}}.dump() +
      "\n";
  flush(true);
}

Journal::~Journal() {
  if (fd_ < 0) return;
  try {
    flush(true);
  } catch (...) {
    // A destructor must not throw; the lines written so far stay recoverable.
  }
  ::close(fd_);
}

void Journal::maybeFlush(double t_s) {
  if (t_s - last_flush_t_s_ < kFlushEvery_s) return;
  last_flush_t_s_ = t_s;
  const auto now = std::chrono::steady_clock::now();
  const bool sync = now - last_sync_ >= std::chrono::milliseconds(500);
  flush(sync);
}

void Journal::frame(const Frame& f) {
  buffer_ += "{\"frame\":";
  buffer_ += detail::frameLine(f);
  buffer_ += "}\n";
  maybeFlush(f.t_s);
}

void Journal::event(const Event& e) {
  buffer_ += "{\"event\":" + detail::eventLine(e) + "}\n";
}

void Journal::flush(bool sync) {
  if (fd_ < 0) return;
  if (!buffer_.empty()) {
    writeAll(fd_, buffer_, path_);
    buffer_.clear();
  }
  if (sync) {
    ::fdatasync(fd_);
    last_sync_ = std::chrono::steady_clock::now();
  }
}

void Journal::finishAndRemove() {
  flush(true);
  ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

JournalRead readJournal(const std::string& path, JournalVisitor& visitor) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "", "cannot open the journal");
  JournalRead rec;
  std::string line;
  bool had_header = false;
  Scenario scenario;
  std::optional<Frame> prev;
  while (std::getline(in, line)) {
    ++rec.lines;
    const bool last = in.peek() == std::char_traits<char>::eof();
    const bool complete = !in.eof();  // getline hit a newline: the line was written whole
    const std::string where = "line " + std::to_string(rec.lines);
    ojson j;
    try {
      j = detail::parseLineOrdered(line, path, where);
    } catch (const json::exception& e) {
      if (last && had_header) {  // the process died mid-write: drop it and say so
        rec.torn_last_line = true;
        rec.torn_detail = where + " (" + std::to_string(line.size()) + " bytes" +
                          (complete ? "" : ", no newline") + ") is not valid JSON and was dropped";
        break;
      }
      throw ConfigError(path, where, line.substr(0, 60),
                        "is not a journal line (" + std::string(e.what()).substr(0, 200) + ")");
    }
    if (!had_header) {
      if (!j.is_object() || j.value("journal", std::string()) != kJournalFormat) {
        throw ConfigError(path, where, line.substr(0, 60), "is not a pavtrainer journal header");
      }
      if (j.value("version", 0) != 1) {
        throw ConfigError(path, where + ".version", detail::excerpt(j.value("version", ojson())),
                          "unknown journal version");
      }
      Session header;
      detail::headerFromJson(json(j.value("header", ojson())), path, where + ".header", header);
      scenario = header.scenario;
      had_header = true;
      visitor.header(header);
    } else if (j.is_object() && j.contains("frame")) {
      Frame f = detail::frameFromJson(j["frame"], path, where + ".frame");
      detail::checkFrameOrder(prev ? &*prev : nullptr, f, scenario, path, where + ".frame");
      visitor.frame(f);
      prev = std::move(f);
    } else if (j.is_object() && j.contains("event")) {
      visitor.event(detail::eventFromJson(j["event"], path, where + ".event"));
    } else {
      throw ConfigError(path, where, line.substr(0, 60), "is neither a frame nor an event");
    }
  }
  if (!had_header) throw ConfigError(path, "line 1", "", "empty: not a pavtrainer journal");
  return rec;
}

}  // namespace pav::recordings

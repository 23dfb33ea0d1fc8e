#include "recordings/session_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "recordings/config_error.hpp"
#include "recordings/json_read.hpp"
#include "recordings/metrics.hpp"
#include "recordings/params_json.hpp"
#include "recordings/session_json.hpp"

namespace pav::recordings {

using nlohmann::json;

namespace detail {
namespace {

const json& member(const json& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw ConfigError(file, where + "." + key, "(missing)", "is required");
  return j.at(key);
}

double number(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_number()) throw ConfigError(file, where + "." + key, v.dump(), "must be a number");
  return v.get<double>();
}

// NaN and infinity are written as null: read back as NaN so a replay compares them as written.
double numberOrNull(const json& v, const std::string& file, const std::string& field) {
  if (v.is_null()) return std::nan("");
  if (!v.is_number()) throw ConfigError(file, field, v.dump(), "must be a number or null");
  return v.get<double>();
}

std::optional<double> optionalNumber(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (v.is_null()) return std::nullopt;
  return numberOrNull(v, file, where + "." + key);
}

Eigen::Vector3d vec3(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_array() || v.size() != 3) throw ConfigError(file, where + "." + key, v.dump(), "must be [x, y, z]");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = numberOrNull(v[static_cast<std::size_t>(i)], file, where + "." + key);
  return out;
}

vehicle::Command command(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& c = member(j, key, file, where);
  const std::string w = where + "." + key;
  return {number(c, "roll", file, w), number(c, "pitch", file, w), number(c, "yaw_rate", file, w),
          number(c, "thrust", file, w)};
}

bool boolean(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_boolean()) throw ConfigError(file, where + "." + key, v.dump(), "must be true or false");
  return v.get<bool>();
}

std::size_t count(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_number_unsigned()) throw ConfigError(file, where + "." + key, v.dump(), "must be an integer >= 0");
  return v.get<std::size_t>();
}

std::string text(const json& j, const char* key, const std::string& file, const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_string()) throw ConfigError(file, where + "." + key, v.dump(), "must be a string");
  return v.get<std::string>();
}

}  // namespace

Frame frameFromJson(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw ConfigError(file, where, j.dump().substr(0, 80), "must be a frame object");
  Frame f;
  const json& tick = member(j, "tick", file, where);
  if (!tick.is_number_integer()) throw ConfigError(file, where + ".tick", tick.dump(), "must be an integer");
  f.tick = tick.get<std::int64_t>();
  f.t_s = number(j, "t", file, where);
  f.p_WB = vec3(j, "position", file, where);
  f.v_WB_W = vec3(j, "velocity", file, where);
  f.rpy_rad = vec3(j, "attitude_rpy", file, where);
  f.pilot = command(j, "pilot", file, where);
  f.avoidance = command(j, "avoidance", file, where);
  f.total = command(j, "total", file, where);
  const json& raw = member(j, "pilot_raw", file, where);
  if (!raw.is_array() || raw.size() != 4) throw ConfigError(file, where + ".pilot_raw", raw.dump(), "must be 4 numbers");
  for (std::size_t i = 0; i < 4; ++i) f.pilot_raw[i] = numberOrNull(raw[i], file, where + ".pilot_raw");
  f.pilot_connected = boolean(j, "pilot_connected", file, where);
  f.sensor_valid = boolean(j, "sensor_valid", file, where);
  f.F_rep_B = vec3(j, "f_rep", file, where);
  f.F_capped_B = vec3(j, "f_capped", file, where);
  f.n_points = count(j, "n_points", file, where);
  f.n_in_soi = count(j, "n_in_soi", file, where);
  f.n_nonfinite = count(j, "n_nonfinite", file, where);
  f.closest_point_m = optionalNumber(j, "closest_point", file, where);
  f.clearance_m = optionalNumber(j, "clearance", file, where);
  f.in_contact = boolean(j, "in_contact", file, where);
  if (j.contains("f_rep_optical")) f.F_rep_C = vec3(j, "f_rep_optical", file, where);  // experiment sessions
  if (j.contains("control_optical")) f.control_C = vec3(j, "control_optical", file, where);
  return f;
}

Event eventFromJson(const json& j, const std::string& file, const std::string& where) {
  const json& tick = member(j, "tick", file, where);
  if (!tick.is_number_integer()) throw ConfigError(file, where + ".tick", tick.dump(), "must be an integer");
  return {tick.get<std::int64_t>(), number(j, "t", file, where), text(j, "type", file, where),
          text(j, "detail", file, where)};
}

void headerFromJson(const json& j, const std::string& file, const std::string& where, Session& s) {
  if (!j.is_object()) throw ConfigError(file, where, j.dump().substr(0, 80), "must be a header object");
  const std::string format = j.value("format", std::string());
  if (format != kSessionFormat) {
    throw ConfigError(file, where + ".format", json(format).dump(), "is not a pavtrainer session");
  }
  const json& version = member(j, "format_version", file, where);
  if (version != kSessionFormatVersion) {
    throw ConfigError(file, where + ".format_version", version.dump(),
                      "unknown version (this build reads version " + std::to_string(kSessionFormatVersion) + ")");
  }
  s.software_version = text(j, "software_version", file, where);
  s.software_commit = text(j, "software_commit", file, where);
  s.created_utc = text(j, "created_utc", file, where);
  s.participant = text(j, "participant", file, where);
  s.condition = text(j, "condition", file, where);
  s.scenario_path = text(j, "scenario_path", file, where);
  s.replay_of = text(j, "replay_of", file, where);
  const json& overrides = member(j, "overrides", file, where);
  if (!overrides.is_array()) throw ConfigError(file, where + ".overrides", overrides.dump(), "must be an array");
  for (const auto& o : overrides) s.overrides.push_back(o.is_string() ? o.get<std::string>() : o.dump());
  s.sensor = text(j, "sensor", file, where);
  s.pilot = text(j, "pilot", file, where);
  const json& dev = member(j, "input_device", file, where);
  s.input_device_name = text(dev, "name", file, where + ".input_device");
  s.input_device_guid = text(dev, "guid", file, where + ".input_device");
  s.input_mapping = text(dev, "mapping", file, where + ".input_device");
  s.scenario = scenarioFromJson(member(j, "scenario", file, where), file, where + ".scenario");
}

}  // namespace detail

Session readSession(const std::string& path) {
  const json j = detail::parseFile(path);
  Session s;
  if (!j.is_object()) throw ConfigError(path, "(top level)", j.dump().substr(0, 80), "is not a session object");
  for (const char* key : {"header", "frames", "events", "summary"}) {
    if (!j.contains(key)) throw ConfigError(path, key, "(missing)", "is required: not a complete session");
  }
  detail::headerFromJson(j["header"], path, "header", s);
  const json& frames = j["frames"];
  const json& events = j["events"];
  if (!frames.is_array()) throw ConfigError(path, "frames", frames.dump().substr(0, 80), "must be an array");
  if (!events.is_array()) throw ConfigError(path, "events", events.dump().substr(0, 80), "must be an array");
  s.frames.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    s.frames.push_back(detail::frameFromJson(frames[i], path, "frames[" + std::to_string(i) + "]"));
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    s.events.push_back(detail::eventFromJson(events[i], path, "events[" + std::to_string(i) + "]"));
  }
  const std::string status = j["summary"].value("status", std::string());
  if (status != "completed" && status != "aborted") {
    throw ConfigError(path, "summary.status", json(status).dump(), "must be \"completed\" or \"aborted\"");
  }
  s.summary = summarize(s.scenario, s.frames, s.events, status);
  return s;
}

// ---- journal ----------------------------------------------------------------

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
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create the journal: " + std::strerror(errno));
  buffer_ = json{{"journal", kJournalFormat}, {"version", 1}, {"header", detail::headerJson(session)}}.dump() + "\n";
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

Recovery recoverJournal(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "", "cannot open the journal");
  Recovery rec;
  std::string line;
  bool had_header = false;
  while (std::getline(in, line)) {
    ++rec.lines;
    const bool last = in.peek() == std::char_traits<char>::eof();
    const bool complete = !in.eof();  // getline hit a newline: the line was written whole
    const std::string where = "line " + std::to_string(rec.lines);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      if (last && had_header) {  // the process died mid-write: drop it and say so
        rec.torn_last_line = true;
        rec.torn_detail = where + " (" + std::to_string(line.size()) + " bytes" +
                          (complete ? "" : ", no newline") + ") is not valid JSON and was dropped";
        break;
      }
      throw ConfigError(path, where, line.substr(0, 60), "is not a journal line (" + std::string(e.what()) + ")");
    }
    if (!had_header) {
      if (!j.is_object() || j.value("journal", std::string()) != kJournalFormat) {
        throw ConfigError(path, where, line.substr(0, 60), "is not a pavtrainer journal header");
      }
      if (j.value("version", 0) != 1) {
        throw ConfigError(path, where + ".version", j.value("version", json()).dump(), "unknown journal version");
      }
      detail::headerFromJson(j.value("header", json()), path, where + ".header", rec.session);
      had_header = true;
    } else if (j.is_object() && j.contains("frame")) {
      rec.session.frames.push_back(detail::frameFromJson(j["frame"], path, where + ".frame"));
    } else if (j.is_object() && j.contains("event")) {
      rec.session.events.push_back(detail::eventFromJson(j["event"], path, where + ".event"));
    } else {
      throw ConfigError(path, where, line.substr(0, 60), "is neither a frame nor an event");
    }
  }
  if (!had_header) throw ConfigError(path, "line 1", "", "empty: not a pavtrainer journal");
  rec.session.summary = summarize(rec.session.scenario, rec.session.frames, rec.session.events, "aborted");
  return rec;
}

}  // namespace pav::recordings

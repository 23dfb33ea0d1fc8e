#include "recordings/session_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "recordings/config_error.hpp"
#include "recordings/frame_fields.hpp"
#include "recordings/json_read.hpp"
#include "recordings/metrics.hpp"
#include "recordings/output_policy.hpp"
#include "recordings/params_json.hpp"
#include "recordings/session_json.hpp"

namespace pav::recordings {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

namespace detail {
namespace {

template <class J>
const J& member(const J& j, const char* key, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw ConfigError(file, where + "." + key, "(missing)", "is required");
  return j.at(key);
}

template <class J>
double number(const J& j, const char* key, const std::string& file, const std::string& where) {
  const J& v = member(j, key, file, where);
  if (!v.is_number()) throw ConfigError(file, where + "." + key, detail::excerpt(v), "must be a number");
  return v.template get<double>();
}

// NaN and infinity are written as null: read back as NaN so a replay compares them as written.
template <class J>
double numberOrNull(const J& v, const std::string& file, const std::string& field) {
  if (v.is_null()) return std::nan("");
  if (!v.is_number()) throw ConfigError(file, field, detail::excerpt(v), "must be a number or null");
  return v.template get<double>();
}

template <class J>
bool boolean(const J& j, const char* key, const std::string& file, const std::string& where) {
  const J& v = member(j, key, file, where);
  if (!v.is_boolean())
    throw ConfigError(file, where + "." + key, detail::excerpt(v), "must be true or false");
  return v.template get<bool>();
}

template <class J>
std::string text(const J& j, const char* key, const std::string& file, const std::string& where) {
  const J& v = member(j, key, file, where);
  if (!v.is_string()) throw ConfigError(file, where + "." + key, detail::excerpt(v), "must be a string");
  return v.template get<std::string>();
}

// A visitor of frame_fields.hpp: each field from its key, with the rules the writer's output satisfies.
class FrameReader {
 public:
  FrameReader(const ojson& j, const std::string& file, const std::string& where)
      : j_(j), file_(file), where_(where) {}

  void operator()(const FieldInfo& i, std::int64_t& v) {
    const ojson& x = member(j_, i.key, file_, where_);
    if (!x.is_number_integer()) fail(i, x, "must be an integer");
    v = x.get<std::int64_t>();
  }
  void operator()(const FieldInfo& i, std::size_t& v) {
    const ojson& x = member(j_, i.key, file_, where_);
    if (!x.is_number_unsigned()) fail(i, x, "must be an integer >= 0");
    v = x.get<std::size_t>();
  }
  void operator()(const FieldInfo& i, double& v) { v = number(j_, i.key, file_, where_); }
  void operator()(const FieldInfo& i, bool& v) { v = boolean(j_, i.key, file_, where_); }
  void operator()(const FieldInfo& i, Eigen::Vector3d& v) {
    const ojson& x = member(j_, i.key, file_, where_);
    if (!x.is_array() || x.size() != 3) fail(i, x, "must be [x, y, z]");
    for (int k = 0; k < 3; ++k) v[k] = numberOrNull(x[static_cast<std::size_t>(k)], file_, field(i));
  }
  void operator()(const FieldInfo& i, vehicle::Command& c) {
    const ojson& x = member(j_, i.key, file_, where_);
    const std::string w = field(i);
    c = {number(x, "roll", file_, w), number(x, "pitch", file_, w), number(x, "yaw_rate", file_, w),
         number(x, "thrust", file_, w)};
  }
  void operator()(const FieldInfo& i, std::array<double, 4>& a) {
    const ojson& x = member(j_, i.key, file_, where_);
    if (!x.is_array() || x.size() != 4) fail(i, x, "must be 4 numbers");
    for (std::size_t k = 0; k < 4; ++k) a[k] = numberOrNull(x[k], file_, field(i));
  }
  template <class T>
  void operator()(const FieldInfo& i, std::optional<T>& v) {
    v.reset();
    if (i.presence == Presence::kWhenSet) {
      if (!j_.contains(i.key)) return;  // an older session, or one without this kind of data
    } else if (member(j_, i.key, file_, where_).is_null()) {
      return;
    }
    T value{};
    (*this)(i, value);
    v = value;
  }
  void operator()(const FieldInfo& i, std::vector<FrameExtra>& extra) {
    extra.clear();
    if (!j_.contains(i.key)) return;
    const ojson& x = j_.at(i.key);
    if (!x.is_object()) fail(i, x, "must be an object of {name: number or null}");
    for (const auto& [name, value] : x.items()) {
      const std::string w = field(i) + "." + name;
      if (!validExtraName(name))
        throw ConfigError(file_, w, detail::excerpt(value), "is not a field name ([a-z][a-z0-9_.]*)");
      std::optional<double> number;
      if (!value.is_null()) number = numberOrNull(value, file_, w);
      extra.push_back({name, number});
    }
  }

 private:
  std::string field(const FieldInfo& i) const { return where_ + "." + i.key; }
  [[noreturn]] void fail(const FieldInfo& i, const ojson& value, const char* rule) const {
    throw ConfigError(file_, field(i), detail::excerpt(value), rule);
  }
  const ojson& j_;
  const std::string& file_;
  const std::string& where_;
};

}  // namespace

Frame frameFromJson(const ojson& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw ConfigError(file, where, detail::excerpt(j), "must be a frame object");
  Frame f;
  FrameReader reader(j, file, where);
  visitFields(f, reader);
  return f;
}

Event eventFromJson(const ojson& j, const std::string& file, const std::string& where) {
  const ojson& tick = member(j, "tick", file, where);
  if (!tick.is_number_integer())
    throw ConfigError(file, where + ".tick", detail::excerpt(tick), "must be an integer");
  Event e{tick.get<std::int64_t>(), number(j, "t", file, where), text(j, "type", file, where),
          text(j, "detail", file, where)};
  if (j.contains("impact")) {  // sessions before the closing speed was recorded have none
    const ojson& x = j["impact"];
    const std::string w = where + ".impact";
    if (!x.is_object()) throw ConfigError(file, w, detail::excerpt(x), "must be an object");
    Impact i;
    const ojson& id = member(x, "obstacle", file, w);
    if (id.is_number_integer()) {
      i.obstacle_id = id.get<int>();
    } else if (!id.is_null()) {
      throw ConfigError(file, w + ".obstacle", detail::excerpt(id),
                        "must be an obstacle id or null (ground)");
    }
    i.speed_mps = number(x, "speed", file, w);
    for (const auto& [key, out] :
         {std::pair<const char*, Eigen::Vector3d*>{"point", &i.p_W}, {"normal", &i.n_W}}) {
      const ojson& v = member(x, key, file, w);
      if (!v.is_array() || v.size() != 3 ||
          !std::all_of(v.begin(), v.end(), [](const ojson& c) { return c.is_number(); }))
        throw ConfigError(file, w + "." + key, detail::excerpt(v), "must be [x, y, z]");
      for (std::size_t k = 0; k < 3; ++k) (*out)[static_cast<Eigen::Index>(k)] = v[k].get<double>();
    }
    e.impact = i;
  }
  return e;
}

void headerFromJson(const json& j, const std::string& file, const std::string& where, Session& s) {
  if (!j.is_object()) throw ConfigError(file, where, detail::excerpt(j), "must be a header object");
  const std::string format = j.value("format", std::string());
  if (format != kSessionFormat) {
    throw ConfigError(file, where + ".format", detail::excerpt(json(format)), "is not a pavtrainer session");
  }
  const json& version = member(j, "format_version", file, where);
  if (version != kSessionFormatVersion) {
    throw ConfigError(
        file, where + ".format_version", detail::excerpt(version),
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
  if (!overrides.is_array())
    throw ConfigError(file, where + ".overrides", detail::excerpt(overrides), "must be an array");
  for (const auto& o : overrides) s.overrides.push_back(o.is_string() ? o.get<std::string>() : o.dump());
  if (j.contains("what_if")) s.what_if = text(j, "what_if", file, where);  // sessions before it have none
  // Provenance added with issue 15: absent in older sessions; replay does not need it (the scenario and the
  // recorded stick are the whole input), so it is carried, not checked beyond its types.
  if (j.contains("haptics")) s.haptics = text(j, "haptics", file, where);
  if (j.contains("pilot_script") && j["pilot_script"].is_object()) {
    const json& ps = j["pilot_script"];
    s.pilot_script_path = text(ps, "path", file, where + ".pilot_script");
    s.pilot_script_json = member(ps, "content", file, where + ".pilot_script").dump();
  }
  if (j.contains("participant_model") && j["participant_model"].is_object()) {
    const json& pm = j["participant_model"];
    const std::string w = where + ".participant_model";
    input::OperatorParams p;
    p.id = text(pm, "id", file, w);
    p.reaction_delay_s = number(pm, "reaction_delay", file, w);
    p.neuromuscular_lag_s = number(pm, "neuromuscular_lag", file, w);
    p.gain = number(pm, "gain", file, w);
    p.remnant_std = number(pm, "remnant", file, w);
    p.remnant_lag_s = number(pm, "remnant_lag", file, w);
    const json& seed = member(pm, "seed", file, w);
    if (!seed.is_number_unsigned())
      throw ConfigError(file, w + ".seed", detail::excerpt(seed), "must be an integer >= 0");
    p.seed = seed.get<std::uint64_t>();
    s.participant_model = p;
  }
  s.sensor = text(j, "sensor", file, where);
  s.pilot = text(j, "pilot", file, where);
  const json& dev = member(j, "input_device", file, where);
  s.input_device_name = text(dev, "name", file, where + ".input_device");
  s.input_device_guid = text(dev, "guid", file, where + ".input_device");
  s.input_mapping = text(dev, "mapping", file, where + ".input_device");
  s.scenario = scenarioFromJson(member(j, "scenario", file, where), file, where + ".scenario");
}

}  // namespace detail

namespace {

// Frames as the runner writes them: tick >= 0 and strictly increasing, t = tick / physics_hz (to rounding).
// A reversed or duplicated frame would make export drop rows while reporting all, and replay refuse late.
void checkFrameOrder(const Frame* prev, const Frame& f, const Scenario& sc, const std::string& file,
                     const std::string& where) {
  {
    if (f.tick < 0) throw ConfigError(file, where + ".tick", std::to_string(f.tick), "must be >= 0");
    if (prev && f.tick <= prev->tick) {
      throw ConfigError(
          file, where + ".tick", std::to_string(f.tick),
          "ticks must increase strictly (the frame before has tick " + std::to_string(prev->tick) + ")");
    }
    const double expect = static_cast<double>(f.tick) / sc.physics_hz;
    if (!(std::abs(f.t_s - expect) <= 1e-9 * std::max(1.0, std::abs(expect)))) {
      std::ostringstream v, rule;
      v.precision(17);
      v << f.t_s;
      rule.precision(17);
      rule << "must be tick / physics_hz = " << expect << " s";
      throw ConfigError(file, where + ".t", v.str(), rule.str());
    }
  }
}

}  // namespace

Session readSession(const std::string& path) {
  const ojson j = detail::parseFileOrdered(path);  // ordered: a frame's extra fields keep their order
  Session s;
  if (!j.is_object()) throw ConfigError(path, "(top level)", detail::excerpt(j), "is not a session object");
  for (const char* key : {"header", "frames", "events", "summary"}) {
    if (!j.contains(key)) throw ConfigError(path, key, "(missing)", "is required: not a complete session");
  }
  detail::headerFromJson(json(j["header"]), path, "header", s);
  const ojson& frames = j["frames"];
  const ojson& events = j["events"];
  if (!frames.is_array()) throw ConfigError(path, "frames", detail::excerpt(frames), "must be an array");
  if (!events.is_array()) throw ConfigError(path, "events", detail::excerpt(events), "must be an array");
  s.frames.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    s.frames.push_back(detail::frameFromJson(frames[i], path, "frames[" + std::to_string(i) + "]"));
  }
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    checkFrameOrder(i ? &s.frames[i - 1] : nullptr, s.frames[i], s.scenario, path,
                    "frames[" + std::to_string(i) + "]");
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    s.events.push_back(detail::eventFromJson(events[i], path, "events[" + std::to_string(i) + "]"));
  }
  const std::string status = j["summary"].value("status", std::string());
  if (status != "completed" && status != "aborted" && status != "crashed") {
    throw ConfigError(path, "summary.status", detail::excerpt(json(status)),
                      "must be \"completed\", \"aborted\" or \"crashed\"");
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
  requireReplaceable(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create the journal: " + std::strerror(errno));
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
                        "is not a journal line (" + std::string(e.what()) + ")");
    }
    if (!had_header) {
      if (!j.is_object() || j.value("journal", std::string()) != kJournalFormat) {
        throw ConfigError(path, where, line.substr(0, 60), "is not a pavtrainer journal header");
      }
      if (j.value("version", 0) != 1) {
        throw ConfigError(path, where + ".version", j.value("version", json()).dump(),
                          "unknown journal version");
      }
      detail::headerFromJson(json(j.value("header", ojson())), path, where + ".header", rec.session);
      had_header = true;
    } else if (j.is_object() && j.contains("frame")) {
      auto& fr = rec.session.frames;
      fr.push_back(detail::frameFromJson(j["frame"], path, where + ".frame"));
      checkFrameOrder(fr.size() > 1 ? &fr[fr.size() - 2] : nullptr, fr.back(), rec.session.scenario, path,
                      where + ".frame");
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

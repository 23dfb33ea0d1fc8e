#include "recordings/session/session.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "recordings/json/detail/params_json.hpp"
#include "recordings/json/detail/session_json.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/session/compressed_file.hpp"
#include "recordings/session/frame_fields.hpp"

namespace pav::recordings {
namespace {

using detail::vec3Json;
using nlohmann::json;

// Absent values are null, never a number: analysis tools must not mistake them for data.
json optionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// Frames are most of a session's bytes and of its write time, so they are
// formatted directly: std::to_chars gives the shortest text that reads back
// to the same double (what nlohmann writes too), without building a DOM.
// A visitor of frame_fields.hpp: one overload per member type.
class FrameWriter {
 public:
  explicit FrameWriter(std::string& out) : out_(out) {}

  void operator()(const FieldInfo& i, std::int64_t v) { key(i.key).integer(v); }
  void operator()(const FieldInfo& i, std::size_t v) { key(i.key).integer(static_cast<long long>(v)); }
  void operator()(const FieldInfo& i, double v) { key(i.key).num(v); }
  void operator()(const FieldInfo& i, bool v) { key(i.key).raw(v ? "true" : "false"); }
  void operator()(const FieldInfo& i, const Eigen::Vector3d& v) { key(i.key).vec(v); }
  void operator()(const FieldInfo& i, const vehicle::Command& c) {
    key(i.key).raw("{\"roll\":").num(c.roll_rad).raw(",\"pitch\":").num(c.pitch_rad).raw(",\"yaw_rate\":");
    num(c.yaw_rate_radps).raw(",\"thrust\":").num(c.thrust_n).raw("}");
  }
  void operator()(const FieldInfo& i, const std::array<double, 4>& a) {
    key(i.key).raw("[").num(a[0]).raw(",").num(a[1]).raw(",").num(a[2]).raw(",").num(a[3]).raw("]");
  }
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>& v) {
    if (v) {
      (*this)(i, *v);
    } else if (i.presence == Presence::kAlways) {
      key(i.key).raw("null");  // absent values are null, never a number
    }
  }
  void operator()(const FieldInfo& i, const std::vector<FrameExtra>& extra) {
    if (extra.empty()) return;
    key(i.key);
    char sep = '{';
    for (const auto& e : extra) {
      out_ += sep;
      sep = ',';
      // Valid names need no escaping; anything else is escaped so the line stays JSON (the reader refuses
      // it).
      if (validExtraName(e.name)) {
        out_ += '"';
        out_ += e.name;
        out_ += "\":";
      } else {
        out_ += json(e.name).dump() + ":";
      }
      if (e.value) {
        num(*e.value);
      } else {
        raw("null");
      }
    }
    out_ += '}';
  }

  void begin() { first_ = true; }
  void end() { out_ += first_ ? "{}" : "}"; }

  FrameWriter& key(const char* k) {
    out_ += first_ ? "{\"" : ",\"";
    first_ = false;
    out_ += k;
    out_ += "\":";
    return *this;
  }
  FrameWriter& num(double v) {
    if (!std::isfinite(v)) {  // never a NaN or inf in the file; validity is explicit
      out_ += "null";
      return *this;
    }
    if (v == 0.0 && std::signbit(v)) {  // "-0" would read back as the integer 0 and lose its sign
      out_ += "-0.0";
      return *this;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
    return *this;
  }
  FrameWriter& integer(long long v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
    return *this;
  }
  FrameWriter& vec(const Eigen::Vector3d& v) {
    out_ += '[';
    num(v.x()).raw(",").num(v.y()).raw(",").num(v.z());
    out_ += ']';
    return *this;
  }
  FrameWriter& raw(const char* text) {
    out_ += text;
    return *this;
  }

 private:
  std::string& out_;
  bool first_ = true;
};

void appendFrame(std::string& out, const Frame& f) {
  FrameWriter w(out);
  visitFields(f, w);
  w.end();
}

// Each field of a frame as the file writes it, by key (an extra as "extra.NAME"); fields not written are not
// listed.
class FieldTexts {
 public:
  template <class T>
  void operator()(const FieldInfo& i, const T& v) {
    std::string text;
    FrameWriter w(text);
    w(i, v);
    if (text.empty()) return;
    // "{"key":VALUE" -> VALUE
    fields.emplace_back(i.key, text.substr(std::string_view(i.key).size() + 4));
  }
  void operator()(const FieldInfo&, const std::vector<FrameExtra>& extra) {
    for (const auto& e : extra) fields.emplace_back("extra." + e.name, e.value ? num(*e.value) : "null");
  }
  std::vector<std::pair<std::string, std::string>> fields;

 private:
  static std::string num(double v) {
    std::string text;
    FrameWriter(text).num(v);
    return text;
  }
};

json participantJson(const std::optional<input::OperatorParams>& p) {
  if (!p) return nullptr;
  return {{"id", p->id},
          {"reaction_delay", p->reaction_delay_s},
          {"neuromuscular_lag", p->neuromuscular_lag_s},
          {"gain", p->gain},
          {"remnant", p->remnant_std},
          {"remnant_lag", p->remnant_lag_s},
          {"haptic_yield", p->haptic_yield},
          {"seed", p->seed}};
}

json metricsJson(const Metrics& m) {
  return {{"min_separation", optionalJson(m.min_separation_m)},
          {"min_ttc", optionalJson(m.min_ttc_s)},
          {"time_below_clearance", m.time_below_clearance_s},
          {"collisions", m.collisions},
          {"stick_rms_roll", m.stick_rms_roll},
          {"stick_rms_pitch", m.stick_rms_pitch},
          {"stick_reversal_rate", m.stick_reversal_rate_hz},
          {"assist_share", m.assist_share},
          {"disagreement", optionalJson(m.disagreement)},
          {"force_sign_reversals", m.force_sign_reversals},
          {"bounces", m.bounces},
          {"standoff", optionalJson(m.standoff_m)},
          {"completion_time", optionalJson(m.completion_time_s)}};
}

json debriefJson(const Debrief& d) {
  return {{"max_speed", d.max_speed_mps},
          {"max_altitude", d.max_altitude_m},
          {"distance", d.distance_m},
          {"flight_time", d.flight_time_s},
          {"time_in_field", d.time_in_field_s},
          {"assist_authority_share", d.assist_authority_share},
          {"closest_approach", optionalJson(d.closest_approach_m)},
          {"closest_traffic", optionalJson(d.closest_traffic_m)}};
}

json lessonResultJson(const std::optional<LessonResult>& r) {
  if (!r) return nullptr;
  json criteria = json::array(), penalties = json::array();
  for (const auto& c : r->criteria)
    criteria.push_back({{"name", c.name},
                        {"passed", c.passed},
                        {"points", c.points},
                        {"max_points", c.max_points},
                        {"detail", c.detail}});
  for (const auto& [what, points] : r->penalties) penalties.push_back({{"what", what}, {"points", points}});
  return {{"name", r->name},
          {"passed", r->passed},
          {"score", r->score},
          {"max_score", r->max_score},
          {"gates_passed", r->gates_passed},
          {"gates_total", r->gates_total},
          {"completion_time", optionalJson(r->completion_time_s)},
          {"criteria", criteria},
          {"penalties", penalties},
          {"reasons", r->reasons}};
}

json summaryJson(const Summary& s) {
  json stop = nullptr;
  if (s.stop) {
    stop = {{"t", s.stop->t_s},
            {"speed", s.stop->speed_mps},
            {"stopped", s.stop->stopped},
            {"in_contact", s.stop->in_contact},
            {"position", vec3Json(s.stop->p_WB)},
            {"clearance", s.stop->clearance_m},
            {"closest_point", s.stop->closest_point_m}};
  }
  return {{"status", s.status},
          {"outcome", s.outcome},
          {"max_impact_speed", optionalJson(s.max_impact_speed_mps)},
          {"in_contact_at_end", s.in_contact_at_end},
          {"duration", s.duration_s},
          {"min_clearance", optionalJson(s.min_clearance_m)},
          {"min_closest_point", optionalJson(s.min_closest_point_m)},
          {"stop", stop},
          {"passed_obstacles", s.passed_obstacles},
          {"climbed_over", s.climbed_over},
          {"max_altitude", s.max_altitude_m},
          {"collisions", s.collisions},
          {"ground_contacts", s.ground_contacts},
          {"final_position", vec3Json(s.final_position_W)},
          {"metrics", metricsJson(s.metrics)},
          {"debrief", debriefJson(s.debrief)},
          {"lesson", lessonResultJson(s.lesson)}};
}

}  // namespace

namespace detail {

nlohmann::json headerJson(const Session& s) {
  json h = {
      {"format", kSessionFormat},
      {"format_version", kSessionFormatVersion},
      {"software_version", s.software_version},
      {"software_commit", s.software_commit},
      {"created_utc", s.created_utc},
      {"participant", s.participant},
      {"condition", s.condition},
      {"scenario_path", s.scenario_path},
      {"replay_of", s.replay_of},
      {"overrides", s.overrides},
      {"what_if", s.what_if},
      {"sensor", s.sensor},
      {"pilot", s.pilot},
      {"input_device",
       {{"name", s.input_device_name}, {"guid", s.input_device_guid}, {"mapping", s.input_mapping}}},
      {"seed", s.scenario.seed},
      // The world's points come from the scenario's seed (as they always have); each simulated
      // participant has its own (input::participantSeed), so a repeat with new noise can keep the world.
      {"seeds",
       {{"world", s.scenario.seed},
        {"participant", s.participant_model ? json(s.participant_model->seed) : json(nullptr)}}},
      {"assist", s.scenario.assist},
      {"assist_mode", assistModeName(s.scenario)},
      {"haptics", s.haptics},
      {"pilot_script", s.pilot_script_json.empty() ? json(nullptr)
                                                   : json{{"path", s.pilot_script_path},
                                                          {"content", json::parse(s.pilot_script_json)}}},
      {"participant_model", participantJson(s.participant_model)},
      {"rates", {{"physics_hz", s.scenario.physics_hz}, {"control_hz", s.scenario.control_hz}}},
      {"scenario", json::parse(scenarioJson(s.scenario))}};
  // Only a batch cell's session has it: every other session keeps its bytes.
  if (s.study) {
    h["study"] = {{"experiment", s.study->experiment},
                  {"experiment_hash", s.study->experiment_hash},
                  {"cell", s.study->cell},
                  {"config_hash", s.study->config_hash}};
    if (s.study->position) h["study"]["position"] = *s.study->position;
  }
  if (!s.flight_mode.empty()) h["flight_mode"] = s.flight_mode;  // the keyboard's, a pad's: absent otherwise
  if (!s.lesson_json.empty())  // fly --lesson: absent in every other session
    h["lesson"] = {{"path", s.lesson_path}, {"content", json::parse(s.lesson_json)}};
  return h;
}

std::string frameLine(const Frame& f) {
  std::string out;
  appendFrame(out, f);
  return out;
}

std::string eventLine(const Event& e) {
  json j{{"tick", e.tick}, {"t", e.t_s}, {"type", e.type}, {"detail", e.detail}};
  if (e.impact) {
    const Impact& i = *e.impact;
    j["impact"] = {{"obstacle", i.obstacle_id ? json(*i.obstacle_id) : json(nullptr)},
                   {"speed", i.speed_mps},
                   {"point", vec3Json(i.p_W)},
                   {"normal", vec3Json(i.n_W)}};
  }
  return j.dump();
}

}  // namespace detail

namespace {

// The pieces of a session file, shared by sessionJson and SessionWriter so both give the same bytes. One
// frame and one event per line: the file stays greppable and diffable.
std::string headText(const Session& s) {
  return "{\n\"header\": " + detail::headerJson(s).dump(1) + ",\n\"frames\": [";
}
const char* separator(std::size_t index) {
  return index ? ",\n" : "\n";
}
constexpr const char* kFramesToEvents = "\n],\n\"events\": [";
constexpr const char* kSummaryKey = "\"summary\": ";
std::string tlxBlock(const std::optional<Tlx>& tlx) {
  return tlx ? "\"tlx\": " + tlxJson(*tlx) + ",\n" : std::string();
}
std::string sagatBlock(const std::optional<Sagat>& sagat) {
  return sagat ? "\"sagat\": " + sagatJson(*sagat) + ",\n" : std::string();
}
// After the events: the probes' answers (during the flight), the TLX (after it), the summary.
std::string tailText(const Summary& summary, const std::optional<Sagat>& sagat,
                     const std::optional<Tlx>& tlx) {
  return "\n],\n" + sagatBlock(sagat) + tlxBlock(tlx) + kSummaryKey + summaryJson(summary).dump(1) + "\n}\n";
}

}  // namespace

std::string sessionJson(const Session& s) {
  std::string out = headText(s);
  out.reserve(out.size() + 1024 * s.frames.size());  // ~940 bytes a frame: one allocation
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    out += separator(i);
    appendFrame(out, s.frames[i]);
  }
  out += kFramesToEvents;
  for (std::size_t i = 0; i < s.events.size(); ++i) out += separator(i) + detail::eventLine(s.events[i]);
  out += tailText(s.summary, s.sagat, s.tlx);
  return out;
}

SessionWriter::SessionWriter(const std::string& path, const Session& header)
    : file_(std::make_unique<SessionFileWriter>(path)), buffer_(headText(header)) {}

SessionWriter::~SessionWriter() = default;  // file_ removes its temporary file unless committed

void SessionWriter::maybeFlush() {
  // Written in blocks of about 1 MiB: few system calls, and memory that does not grow with the session.
  if (buffer_.size() < (1u << 20)) return;
  file_->write(buffer_);
  buffer_.clear();
}

void SessionWriter::frame(const Frame& f) {
  if (in_events_) throw std::logic_error(file_->path() + ": a frame after the events");
  buffer_ += separator(frames_++);
  appendFrame(buffer_, f);
  maybeFlush();
}

void SessionWriter::frameText(std::string_view text) {
  if (in_events_) throw std::logic_error(file_->path() + ": a frame after the events");
  buffer_ += separator(frames_++);
  buffer_ += text;
  maybeFlush();
}

void SessionWriter::event(const Event& e) {
  if (!in_events_) buffer_ += kFramesToEvents;
  in_events_ = true;
  buffer_ += separator(events_++);
  buffer_ += detail::eventLine(e);
  maybeFlush();
}

void SessionWriter::finish(const Summary& summary, const std::optional<Tlx>& tlx,
                           const std::optional<Sagat>& sagat) {
  if (!in_events_) buffer_ += kFramesToEvents;
  in_events_ = true;
  file_->write(buffer_);
  buffer_.clear();
  // The summary in a zstd frame of its own: read without the frames (sessionTextTail).
  file_->newFrame();
  file_->write(tailText(summary, sagat, tlx));
  file_->commit();
}

std::string frameText(const Frame& f) {
  return detail::frameLine(f);
}

std::string frameDifference(const Frame& a, const Frame& b) {
  if (detail::frameLine(a) == detail::frameLine(b)) return {};
  FieldTexts ta, tb;
  visitFields(a, ta);
  visitFields(b, tb);
  // Only what the recorded frame has is compared: a field added later is absent there, not different.
  for (const auto& [key, value] : ta.fields) {
    const auto it =
        std::find_if(tb.fields.begin(), tb.fields.end(), [&](const auto& f) { return f.first == key; });
    const std::string replayed = it == tb.fields.end() ? "(absent)" : it->second;
    if (replayed != value) return key + ": recorded " + value + ", replayed " + replayed;
  }
  return {};
}

std::string eventTypeProblem(std::string_view type) {
  static constexpr std::string_view kRunner[] = {
      events::kSoiEnter, events::kSoiExit, events::kCloudNonfinite, events::kCloudFinite,
      events::kSensorStale, events::kSensorFresh, events::kFault, events::kPilotDisconnect,
      events::kPilotConnect, events::kCollision, events::kGroundContact, events::kAssistOn,
      events::kAssistOff, events::kVehicleReset, events::kPilotEnd, events::kFlightMode, events::kGate,
      // the airspace monitor's (docs/airspace.md)
      events::kGateMissed, events::kAirwayEnter, events::kAirwayExit, events::kGeofence,
      events::kGeofenceExit, events::kWrongWay, events::kSpeeding, events::kLosStart, events::kLosEnd,
      events::kConflict, events::kTakeoff, events::kLanded, events::kHardLanding};
  static constexpr std::string_view kRunnerWords[] = {"soi",       "cloud",   "sensor", "pilot",
                                                      "ground",    "assist",  "fault",  "gate",
                                                      "collision", "vehicle", "flight"};
  if (std::find(std::begin(kRunner), std::end(kRunner), type) != std::end(kRunner)) return {};
  const auto rule = [] {
    return std::string(
        "is not an event type: one of the runner's (soi_enter, soi_exit, collision, ground_contact, "
        "cloud_nonfinite, cloud_finite, pilot_disconnect, pilot_connect, sensor_stale, sensor_fresh, fault, "
        "assist_on, assist_off, vehicle_reset, pilot_end, flight_mode; "
        "the "
        "airspace's gate, gate_missed, airway_enter, airway_exit, geofence, geofence_exit, wrong_way, "
        "speeding, "
        "los_start, los_end, conflict, takeoff, landed, hard_landing) "
        "or a component's own <component>_<what> (docs/session-format.md)");
  };
  const auto underscore = type.find('_');
  if (underscore == std::string_view::npos || underscore == 0 || underscore + 1 == type.size()) return rule();
  for (char c : type) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return rule();
  }
  if (type[0] < 'a' || type[0] > 'z') return rule();
  const std::string_view word = type.substr(0, underscore);
  if (std::find(std::begin(kRunnerWords), std::end(kRunnerWords), word) != std::end(kRunnerWords))
    return rule();
  return {};
}

std::string flightModeOfEvent(const Event& e) {
  if (e.type != events::kFlightMode) return {};
  return e.detail.substr(0, e.detail.find(' '));
}

std::optional<int> gateOrderOfEvent(const Event& e) {
  if (e.type != events::kGate && e.type != events::kGateMissed) return std::nullopt;
  int order = 0;
  if (std::sscanf(e.detail.c_str(), "gate %d", &order) != 1 || order <= 0) return std::nullopt;
  return order;
}

bool validExtraName(std::string_view name) {
  if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
  for (char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')) return false;
  }
  return true;
}

void writeSession(const Session& session, const std::string& path) {
  SessionWriter out(path, session);  // in pieces: no second copy of the frames as one string
  for (const auto& f : session.frames) out.frame(f);
  for (const auto& e : session.events) out.event(e);
  out.finish(session.summary, session.tlx, session.sagat);
}

std::string tlxJson(const Tlx& t) {
  json j;
  json r = json::object();
  for (std::size_t i = 0; i < kTlxScales; ++i) r[kTlxScaleKeys[i]] = t.ratings[i];
  j["ratings"] = r;
  j["raw"] = tlxRaw(t.ratings);
  j["source"] = t.source;
  if (t.weights) {
    json w = json::object();
    for (std::size_t i = 0; i < kTlxScales; ++i) w[kTlxScaleKeys[i]] = (*t.weights)[i];
    j["weights"] = w;
    j["weighted"] = tlxWeighted(t.ratings, *t.weights);
  }
  return j.dump();
}

namespace {

// A block inserted before the summary of a complete session file, plain or compressed alike: the text as the
// writer left it, then written again the way it writes it (the summary in a zstd frame of its own),
// atomically. The blocks keep the writer's order (sagat, tlx): one already there or one that follows it
// refuses the insertion.
void addBlockToSession(const std::string& path, const char* key, const std::string& block,
                       const std::vector<std::string>& later_keys) {
  std::string text;
  {
    SessionText in(path);
    text.assign(std::istreambuf_iterator<char>(in.stream()), std::istreambuf_iterator<char>());
  }
  const auto at = text.rfind(std::string("\n") + kSummaryKey);
  if (at == std::string::npos || text.size() < 3 || text.compare(text.size() - 3, 3, "\n}\n") != 0)
    throw std::runtime_error(path + ": not a complete session file (no summary at its end): no " + key +
                             " added");
  // As the writer leaves it: the events' closing bracket, then the blocks, each on a line of its own.
  const auto events_end = text.rfind("\n],\n", at);
  if (events_end == std::string::npos)
    throw std::runtime_error(path + ": not written by pavtrainer (no events before the summary): no " + key +
                             " added");
  const auto has = [&](const std::string& k) { return text.find("\n\"" + k + "\": ", events_end) < at + 1; };
  if (has(key)) throw std::runtime_error(path + ": already holds a " + key + " block");
  std::size_t insert_at = at + 1;
  for (const auto& k : later_keys) {
    if (has(k)) insert_at = std::min(insert_at, text.find("\n\"" + k + "\": ", events_end) + 1);
  }
  text.insert(insert_at, block);
  // The frames' part as it was, the tail (blocks and summary) in a zstd frame of its own.
  SessionFileWriter out(path);
  out.write(std::string_view(text).substr(0, events_end));
  out.newFrame();
  out.write(std::string_view(text).substr(events_end));
  out.commit();
}

}  // namespace

void addTlxToSession(const std::string& path, const Tlx& tlx) {
  checkTlx(tlx, path, "tlx");
  addBlockToSession(path, "tlx", tlxBlock(tlx), {});
}

void addSagatToSession(const std::string& path, const Sagat& sagat) {
  checkSagat(sagat, path, "sagat");
  addBlockToSession(path, "sagat", sagatBlock(sagat), {"tlx"});
}

namespace {
json sagatAnswerJson(const SagatAnswer& a, SagatQuery q) {
  json j;
  j["kind"] = a.kind == SagatAnswer::Kind::kValue  ? "value"
              : a.kind == SagatAnswer::Kind::kNone ? "none"
                                                   : "unknown";
  if (a.kind == SagatAnswer::Kind::kValue) {
    j["distance_m"] = a.distance_m;
    if (sagatHasBearing(q)) j["bearing_deg"] = a.bearing_deg;
  }
  return j;
}
}  // namespace

std::string sagatJson(const Sagat& s) {
  json probes = json::array();
  for (const auto& p : s.probes) {
    json items = json::array();
    for (const auto& it : p.items) {
      json truth;
      truth["distance_m"] = it.truth.distance_m ? json(*it.truth.distance_m) : json(nullptr);
      if (sagatHasBearing(it.query))
        truth["bearing_deg"] = it.truth.bearing_deg ? json(*it.truth.bearing_deg) : json(nullptr);
      items.push_back({{"query", sagatQueryKey(it.query)},
                       {"truth", truth},
                       {"answer", sagatAnswerJson(it.answer, it.query)},
                       {"correct", sagatCorrect(it)}});
    }
    probes.push_back({{"tick", p.tick}, {"t", p.t_s}, {"items", items}});
  }
  json j;
  j["source"] = s.source;
  j["probes"] = probes;
  j["score"] = sagatScore(s) ? json(*sagatScore(s)) : json(nullptr);
  return j.dump();
}

}  // namespace pav::recordings

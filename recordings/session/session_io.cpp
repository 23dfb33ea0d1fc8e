#include "recordings/session/session_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "recordings/json/detail/json_read.hpp"
#include "recordings/json/detail/params_json.hpp"
#include "recordings/json/detail/session_json.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/compressed_file.hpp"
#include "recordings/session/frame_fields.hpp"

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
  if (const std::string problem = eventTypeProblem(e.type); !problem.empty())
    throw ConfigError(file, where + ".type", detail::excerpt(json(e.type)), problem);
  return e;
}

namespace {

// A non-negative integer member (seeds, cells, positions).
std::uint64_t unsignedNumber(const json& j, const char* key, const std::string& file,
                             const std::string& where) {
  const json& v = member(j, key, file, where);
  if (!v.is_number_unsigned())
    throw ConfigError(file, where + "." + key, detail::excerpt(v), "must be an integer >= 0");
  return v.get<std::uint64_t>();
}

void checkFormat(const json& j, const std::string& file, const std::string& where) {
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
}

// Who flew what, when, from which files: carried for people and tools, checked only for its types.
void readProvenance(const json& j, const std::string& file, const std::string& where, Session& s) {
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
  // The haptics law, the pilot script and the lesson: absent in older sessions; replay does not need them
  // (the scenario and the recorded stick are the whole input), so they are carried, not checked beyond their
  // types.
  if (j.contains("haptics")) s.haptics = text(j, "haptics", file, where);
  if (j.contains("flight_mode")) {  // the keyboard's or a pad's starting mode (input/flight_mode.hpp)
    s.flight_mode = text(j, "flight_mode", file, where);
    if (s.flight_mode != "manual" && s.flight_mode != "altitude" && s.flight_mode != "position")
      throw ConfigError(file, where + ".flight_mode", detail::excerpt(j["flight_mode"]),
                        "must be manual, altitude or position");
  }
  if (j.contains("pilot_script") && j["pilot_script"].is_object()) {
    const json& ps = j["pilot_script"];
    s.pilot_script_path = text(ps, "path", file, where + ".pilot_script");
    s.pilot_script_json = member(ps, "content", file, where + ".pilot_script").dump();
  }
  if (j.contains("lesson") && j["lesson"].is_object()) {  // fly --lesson (docs/lessons.md)
    const json& l = j["lesson"];
    s.lesson_path = text(l, "path", file, where + ".lesson");
    const json& content = member(l, "content", file, where + ".lesson");
    if (!content.is_object())
      throw ConfigError(file, where + ".lesson.content", detail::excerpt(content), "must be a lesson object");
    s.lesson_json = content.dump();
  }
}

input::OperatorParams participantModelFromJson(const json& pm, const std::string& file,
                                               const std::string& w) {
  input::OperatorParams p;
  p.id = text(pm, "id", file, w);
  p.reaction_delay_s = number(pm, "reaction_delay", file, w);
  p.neuromuscular_lag_s = number(pm, "neuromuscular_lag", file, w);
  p.gain = number(pm, "gain", file, w);
  p.remnant_std = number(pm, "remnant", file, w);
  p.remnant_lag_s = number(pm, "remnant_lag", file, w);
  if (pm.contains("haptic_yield")) p.haptic_yield = number(pm, "haptic_yield", file, w);  // newer sessions
  p.seed = unsignedNumber(pm, "seed", file, w);
  return p;
}

// A batch cell's stamp (docs/studies.md).
StudyStamp studyStampFromJson(const json& st, const std::string& file, const std::string& w) {
  StudyStamp study;
  study.experiment = text(st, "experiment", file, w);
  study.experiment_hash = text(st, "experiment_hash", file, w);
  study.config_hash = text(st, "config_hash", file, w);
  study.cell = unsignedNumber(st, "cell", file, w);
  // The condition's place in the participant's order; older cells have none.
  if (st.contains("position")) study.position = unsignedNumber(st, "position", file, w);
  return study;
}

// The header repeats the scenario's seed and rates for people and tools; the scenario is what replays, so
// a header that says otherwise is refused rather than silently ignored.
void checkAgreesWithScenario(const json& j, const std::string& file, const std::string& where,
                             const Scenario& sc) {
  const auto agrees = [&](const json& value, std::uint64_t expected, const std::string& field) {
    if (value.is_number_unsigned() && value.get<std::uint64_t>() == expected) return;
    throw ConfigError(file, where + "." + field, detail::excerpt(value),
                      "contradicts " + where + ".scenario." + field + " = " + std::to_string(expected) +
                          " (the scenario is what flies and replays)");
  };
  agrees(member(j, "seed", file, where), sc.seed, "seed");
  const json& rates = member(j, "rates", file, where);
  agrees(member(rates, "physics_hz", file, where + ".rates"), static_cast<std::uint64_t>(sc.physics_hz),
         "rates.physics_hz");
  agrees(member(rates, "control_hz", file, where + ".rates"), static_cast<std::uint64_t>(sc.control_hz),
         "rates.control_hz");
}

}  // namespace

void headerFromJson(const json& j, const std::string& file, const std::string& where, Session& s) {
  checkFormat(j, file, where);
  readProvenance(j, file, where, s);
  if (j.contains("participant_model") && j["participant_model"].is_object())
    s.participant_model =
        participantModelFromJson(j["participant_model"], file, where + ".participant_model");
  if (j.contains("study") && j["study"].is_object())
    s.study = studyStampFromJson(j["study"], file, where + ".study");
  s.sensor = text(j, "sensor", file, where);
  s.pilot = text(j, "pilot", file, where);
  const json& dev = member(j, "input_device", file, where);
  s.input_device_name = text(dev, "name", file, where + ".input_device");
  s.input_device_guid = text(dev, "guid", file, where + ".input_device");
  s.input_mapping = text(dev, "mapping", file, where + ".input_device");
  s.scenario = scenarioFromJson(member(j, "scenario", file, where), file, where + ".scenario");
  checkAgreesWithScenario(j, file, where, s.scenario);
}

namespace {
// One rating or weight: a whole number (52.5 is no tick of the scale).
int tlxNumber(const json& obj, const char* key, const std::string& file, const std::string& where) {
  const std::string field = where + "." + key;
  if (!obj.is_object() || !obj.contains(key)) throw ConfigError(file, field, "(missing)", "is required");
  const json& v = obj[key];
  if (!v.is_number()) throw ConfigError(file, field, excerpt(v), "must be a number");
  const double d = v.get<double>();
  if (!(d == std::floor(d)) || std::fabs(d) > 1e6)
    throw ConfigError(file, field, excerpt(v), "must be a whole number (the scale's ticks are 0, 5, .. 100)");
  return static_cast<int>(d);
}
}  // namespace

Tlx tlxFromJson(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw ConfigError(file, where, excerpt(j), "must be an object");
  Tlx t;
  const json& r = member(j, "ratings", file, where);
  for (std::size_t i = 0; i < kTlxScales; ++i)
    t.ratings[i] = tlxNumber(r, kTlxScaleKeys[i], file, where + ".ratings");
  if (j.contains("weights")) {
    TlxWeights w{};
    for (std::size_t i = 0; i < kTlxScales; ++i)
      w[i] = tlxNumber(j["weights"], kTlxScaleKeys[i], file, where + ".weights");
    t.weights = w;
  }
  t.source = text(j, "source", file, where);
  checkTlx(t, file, where);
  // The scores must be those of the answers (a file edited by hand says which).
  const auto agrees = [&](const char* key, double want) {
    const double got = number(j, key, file, where);
    if (std::fabs(got - want) > 1e-9 * std::max(1.0, std::fabs(want)))
      throw ConfigError(file, where + "." + key, excerpt(j[key]),
                        "is not the score of the ratings" + std::string(t.weights ? " and weights" : "") +
                            " (" + std::to_string(want) + ")");
  };
  agrees("raw", tlxRaw(t.ratings));
  if (t.weights) agrees("weighted", tlxWeighted(t.ratings, *t.weights));
  return t;
}

namespace {

std::optional<double> numberOrNone(const json& obj, const char* key, const std::string& file,
                                   const std::string& where) {
  const json& v = member(obj, key, file, where);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) throw ConfigError(file, where + "." + key, excerpt(v), "must be a number or null");
  return v.get<double>();
}

SagatItem sagatItemFromJson(const json& j, const std::string& file, const std::string& where) {
  SagatItem it;
  const std::string key = text(j, "query", file, where);
  const auto q = sagatQueryOf(key);
  if (!q) throw ConfigError(file, where + ".query", key, "must be obstacle, traffic, gate or altitude");
  it.query = *q;
  const json& truth = member(j, "truth", file, where);
  it.truth.distance_m = numberOrNone(truth, "distance_m", file, where + ".truth");
  if (sagatHasBearing(it.query))
    it.truth.bearing_deg = numberOrNone(truth, "bearing_deg", file, where + ".truth");
  const json& answer = member(j, "answer", file, where);
  const std::string kind = text(answer, "kind", file, where + ".answer");
  using K = SagatAnswer::Kind;
  if (kind == "value") {
    it.answer.kind = K::kValue;
    it.answer.distance_m = number(answer, "distance_m", file, where + ".answer");
    if (sagatHasBearing(it.query))
      it.answer.bearing_deg = number(answer, "bearing_deg", file, where + ".answer");
  } else if (kind == "none" || kind == "unknown") {
    it.answer.kind = kind == "none" ? K::kNone : K::kUnknown;
  } else {
    throw ConfigError(file, where + ".answer.kind", kind, "must be value, none or unknown");
  }
  return it;
}

}  // namespace

Sagat sagatFromJson(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object()) throw ConfigError(file, where, excerpt(j), "must be an object");
  Sagat s;
  s.source = text(j, "source", file, where);
  const json& probes = member(j, "probes", file, where);
  if (!probes.is_array()) throw ConfigError(file, where + ".probes", excerpt(probes), "must be an array");
  std::vector<std::pair<std::string, const json*>> verdicts;  // each item's "correct", checked last
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const std::string at = where + ".probes[" + std::to_string(i) + "]";
    SagatProbe p;
    const json& tick = member(probes[i], "tick", file, at);
    if (!tick.is_number_integer()) throw ConfigError(file, at + ".tick", excerpt(tick), "must be an integer");
    p.tick = tick.get<std::int64_t>();
    p.t_s = number(probes[i], "t", file, at);
    const json& items = member(probes[i], "items", file, at);
    if (!items.is_array()) throw ConfigError(file, at + ".items", excerpt(items), "must be an array");
    for (std::size_t k = 0; k < items.size(); ++k) {
      const std::string item = at + ".items[" + std::to_string(k) + "]";
      p.items.push_back(sagatItemFromJson(items[k], file, item));
      (void)boolean(items[k], "correct", file, item);
      verdicts.emplace_back(item, &items[k]);
    }
    s.probes.push_back(std::move(p));
  }
  checkSagat(s, file, where);
  // The verdicts must be the rules' (a file edited by hand says which).
  std::size_t n = 0;
  for (const auto& p : s.probes) {
    for (const auto& it : p.items) {
      const auto& [item, j_item] = verdicts[n++];
      if (j_item->at("correct").get<bool>() != sagatCorrect(it))
        throw ConfigError(file, item + ".correct", excerpt(j_item->at("correct")),
                          "is not the verdict of the scoring rules on its truth and answer");
    }
  }
  const auto score = sagatScore(s);
  const auto got = numberOrNone(j, "score", file, where);
  if (score.has_value() != got.has_value() || (score && std::fabs(*score - *got) > 1e-12))
    throw ConfigError(file, where + ".score", excerpt(j["score"]),
                      "is not the share of items answered right");
  return s;
}

}  // namespace detail

namespace detail {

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

}  // namespace detail

namespace {

// A SAX handler for nlohmann::ordered_json::sax_parse: the top level, the header and the summary as small
// DOMs, each frame and event as its own DOM, handed over and dropped as soon as it is complete.
class SessionSax {
 public:
  using number_integer_t = ojson::number_integer_t;
  using number_unsigned_t = ojson::number_unsigned_t;
  using number_float_t = ojson::number_float_t;
  using string_t = ojson::string_t;
  using binary_t = ojson::binary_t;

  // Mode: kWhole reads everything (the header must come before frames and events, else it throws
  // HeaderLater); kHeaderOnly reads the header alone and stops there; kHeaderKnown takes the header from a
  // kHeaderOnly pass and skips the file's.
  enum class Mode { kWhole, kHeaderOnly, kHeaderKnown };
  struct HeaderLater {};

  SessionSax(const std::string& path, SessionVisitor& v, Mode mode = Mode::kWhole,
             const Session* header = nullptr)
      : path_(path), visitor_(v), guard_(path, ""), mode_(mode) {
    if (header) {
      scenario_ = header->scenario;
      header_done_ = true;
    }
  }
  bool done() const { return mode_ == Mode::kHeaderOnly && header_done_; }

  bool null() { return value(ojson(nullptr)); }
  bool boolean(bool v) { return value(ojson(v)); }
  bool number_integer(number_integer_t v) { return value(ojson(v)); }
  bool number_unsigned(number_unsigned_t v) { return value(ojson(v)); }
  bool number_float(number_float_t v, const string_t&) { return value(ojson(v)); }
  bool string(string_t& v) { return value(ojson(std::move(v))); }
  bool binary(binary_t&) { return value(ojson()); }  // never in JSON text

  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& k) {
    guard_.key(k);
    if (guard_.depth() == 1) {
      top_key_ = k;
      section_ = k == "header"    ? Section::kHeader
                 : k == "frames"  ? Section::kFrames
                 : k == "events"  ? Section::kEvents
                 : k == "summary" ? Section::kSummary
                 : k == "tlx"     ? Section::kTlx
                 : k == "sagat"   ? Section::kSagat
                                  : Section::kOther;  // unknown top-level keys are skipped
      seen(section_);
      if ((mode_ == Mode::kHeaderOnly && section_ != Section::kHeader) ||
          (mode_ == Mode::kHeaderKnown && section_ == Section::kHeader))
        section_ = Section::kOther;
    } else if (capturing_) {
      key_ = std::move(k);
    }
    return true;
  }

  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) {
    std::string what = e.what();
    if (what.size() > 200) what = what.substr(0, 200) + "...";
    throw ConfigError(path_, "", "", "malformed JSON at byte " + std::to_string(byte) + ": " + what);
  }

  void finish() {
    for (const auto& [flag, key] : {std::pair{has_header_, "header"}, std::pair{has_frames_, "frames"},
                                    std::pair{has_events_, "events"}, std::pair{has_summary_, "summary"}}) {
      if (!flag) throw ConfigError(path_, key, "(missing)", "is required: not a complete session");
    }
    if (status_ != "completed" && status_ != "aborted" && status_ != "crashed") {
      throw ConfigError(path_, "summary.status", detail::excerpt(json(status_)),
                        "must be \"completed\", \"aborted\" or \"crashed\"");
    }
    visitor_.status(status_);
  }

 private:
  enum class Section { kNone, kHeader, kFrames, kEvents, kSummary, kTlx, kSagat, kOther };

  void seen(Section s) {
    if (s == Section::kHeader) has_header_ = true;
    if (s == Section::kFrames) has_frames_ = true;
    if (s == Section::kEvents) has_events_ = true;
    if (s == Section::kSummary) has_summary_ = true;
    // Frames are checked against the header's rates: a file with the header after them (keys sorted by
    // another tool) is read again once the header is known.
    if ((s == Section::kFrames || s == Section::kEvents) && !header_done_ && mode_ == Mode::kWhole)
      throw HeaderLater{};
  }

  // Depth of the values that are captured whole: 1 for the header and summary, 2 for a frame or an event.
  int captureDepth() const { return section_ == Section::kFrames || section_ == Section::kEvents ? 2 : 1; }
  bool wanted() const { return section_ != Section::kOther && section_ != Section::kNone; }

  bool open(bool array) {
    const int depth = guard_.depth();  // before this container
    guard_.open(array);
    if (depth == 0) {
      if (array) throw ConfigError(path_, "(top level)", "[an array]", "is not a session object");
      return true;
    }
    if (depth == 1 && (section_ == Section::kFrames || section_ == Section::kEvents)) {
      if (!array) throw ConfigError(path_, top_key_, "{an object}", "must be an array");
      return true;
    }
    if (!capturing_ && depth == captureDepth() && wanted()) {
      capturing_ = true;
      root_ = array ? ojson::array() : ojson::object();
      stack_.assign(1, &root_);
      return true;
    }
    if (capturing_) {
      ojson child = array ? ojson::array() : ojson::object();
      ojson& parent = *stack_.back();
      ojson* at;
      if (parent.is_array()) {
        parent.push_back(std::move(child));
        at = &parent.back();
      } else {
        at = &(parent[key_] = std::move(child));
      }
      stack_.push_back(at);
    }
    return true;
  }

  bool close() {
    guard_.close();
    if (capturing_) {
      stack_.pop_back();
      if (stack_.empty()) complete();
    }
    return !done();  // false stops the parse
  }

  bool value(ojson v) {
    const int depth = guard_.depth();
    if (depth == 0) throw ConfigError(path_, "(top level)", detail::excerpt(v), "is not a session object");
    if (capturing_) {
      ojson& parent = *stack_.back();
      if (parent.is_array())
        parent.push_back(std::move(v));
      else
        parent[key_] = std::move(v);
      return true;
    }
    if (depth == 1 && (section_ == Section::kFrames || section_ == Section::kEvents))
      throw ConfigError(path_, top_key_, detail::excerpt(v), "must be an array");
    if (depth == captureDepth() && wanted()) {
      root_ = std::move(v);
      complete();
    }
    return !done();
  }

  // A captured value is whole: hand it over.
  void complete() {
    capturing_ = false;
    stack_.clear();
    switch (section_) {
      case Section::kHeader: {
        Session header;
        detail::headerFromJson(json(root_), path_, "header", header);
        scenario_ = header.scenario;
        header_done_ = true;
        visitor_.header(header);
        break;
      }
      case Section::kFrames: {
        const std::string where = "frames[" + std::to_string(n_frames_++) + "]";
        Frame f = detail::frameFromJson(root_, path_, where);
        detail::checkFrameOrder(prev_ ? &*prev_ : nullptr, f, scenario_, path_, where);
        visitor_.frame(f);
        prev_ = std::move(f);
        break;
      }
      case Section::kEvents:
        visitor_.event(detail::eventFromJson(root_, path_, "events[" + std::to_string(n_events_++) + "]"));
        break;
      case Section::kSummary:
        status_ = root_.is_object() && root_.contains("status") && root_["status"].is_string()
                      ? root_["status"].get<std::string>()
                      : std::string();
        visitor_.summaryLeaves(detail::flattenJsonValue(root_));
        break;
      case Section::kTlx:
        visitor_.tlx(detail::tlxFromJson(json(root_), path_, "tlx"));
        break;
      case Section::kSagat:
        visitor_.sagat(detail::sagatFromJson(json(root_), path_, "sagat"));
        break;
      default:
        break;
    }
    root_ = ojson();
  }

  const std::string& path_;
  SessionVisitor& visitor_;
  detail::ParseGuard guard_;
  Mode mode_;
  Section section_ = Section::kNone;
  std::string top_key_, key_;
  bool capturing_ = false;
  ojson root_;
  std::vector<ojson*> stack_;  // the open containers of the captured value
  bool has_header_ = false, has_frames_ = false, has_events_ = false, has_summary_ = false;
  bool header_done_ = false;
  Scenario scenario_;
  std::optional<Frame> prev_;
  std::size_t n_frames_ = 0, n_events_ = 0;
  std::string status_;
};

// Everything into one Session (readSession).
class CollectSession final : public SessionVisitor {
 public:
  explicit CollectSession(Session& s) : s_(s) {}
  void header(const Session& h) override { s_ = h; }
  void frame(const Frame& f) override { s_.frames.push_back(f); }
  void event(const Event& e) override { s_.events.push_back(e); }
  void status(const std::string& status) override { status_ = status; }
  void tlx(const Tlx& t) override { s_.tlx = t; }
  void sagat(const Sagat& g) override { s_.sagat = g; }
  std::string status_;

 private:
  Session& s_;
};

}  // namespace

namespace {

// One pass over the file's text, plain or zstd (decompressed as the parser reads: one frame in memory).
void parsePass(const std::string& path, SessionSax& sax) {
  SessionText text(path);
  try {
    ojson::sax_parse(text.stream(), &sax);
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number overflowing a double
    std::string what = e.what();
    if (what.size() > 200) what = what.substr(0, 200) + "...";
    throw ConfigError(path, "", "", "unreadable JSON: " + what);
  }
}

struct HeaderOnly final : SessionVisitor {
  void header(const Session& h) override { header_ = h; }
  void frame(const Frame&) override {}
  void event(const Event&) override {}
  std::optional<Session> header_;
};

}  // namespace

void readSession(const std::string& path, SessionVisitor& visitor) {
  detail::requireRegularFileIfExists(path);
  try {
    SessionSax sax(path, visitor);
    parsePass(path, sax);
    sax.finish();
    return;
  } catch (const SessionSax::HeaderLater&) {
    // Nothing was handed over yet (no header, so no frame). Find the header, then read again.
  }
  HeaderOnly h;
  SessionSax find(path, h, SessionSax::Mode::kHeaderOnly);
  parsePass(path, find);
  if (!h.header_) throw ConfigError(path, "header", "(missing)", "is required: not a complete session");
  visitor.header(*h.header_);
  SessionSax sax(path, visitor, SessionSax::Mode::kHeaderKnown, &*h.header_);
  parsePass(path, sax);
  sax.finish();
}

Session readSessionRecords(const std::string& path) {
  Session s;
  CollectSession collect(s);
  readSession(path, collect);
  s.summary.status = collect.status_;
  return s;
}

void writeSessionFromJournal(const Session& session, const std::string& journal_path, const std::string& path,
                             std::size_t expected_frames) {
  std::ifstream in(journal_path, std::ios::binary);
  if (!in) throw std::runtime_error(journal_path + ": cannot open the journal");
  SessionWriter out(path, session);
  constexpr std::string_view kFrame = "{\"frame\":", kEvent = "{\"event\":";
  std::string line;
  std::size_t n = 0;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    if (line_no == 1) continue;  // the header: the session's own is written
    const std::string_view l(line);
    if (l.starts_with(kFrame) && l.ends_with('}')) {
      out.frameText(l.substr(kFrame.size(), l.size() - kFrame.size() - 1));
      ++n;
    } else if (!l.starts_with(kEvent)) {
      throw std::runtime_error(journal_path + ": line " + std::to_string(line_no) +
                               " is neither a frame nor an event; the journal is kept");
    }
  }
  if (n != expected_frames) {
    throw std::runtime_error(journal_path + ": holds " + std::to_string(n) + " frames, the session has " +
                             std::to_string(expected_frames) + "; the journal is kept");
  }
  for (const auto& e : session.events) out.event(e);
  out.finish(session.summary, session.tlx, session.sagat);
}

}  // namespace pav::recordings

#include "recordings/session.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "recordings/atomic_file.hpp"
#include "recordings/params_json.hpp"
#include "recordings/session_json.hpp"

namespace pav::recordings {
namespace {

using detail::vec3Json;
using nlohmann::json;

// Absent values are null, never a number: analysis tools must not mistake them for data.
json optionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// Frames are most of a session's bytes and of its write time, so they are
// formatted directly: std::to_chars gives the shortest text that reads back
// to the same double (what nlohmann writes too), without building a DOM.
class FrameWriter {
 public:
  explicit FrameWriter(std::string& out) : out_(out) {}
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
  FrameWriter& boolean(bool v) {
    out_ += v ? "true" : "false";
    return *this;
  }
  FrameWriter& optional(const std::optional<double>& v) { return v ? num(*v) : raw("null"); }
  FrameWriter& vec(const Eigen::Vector3d& v) {
    out_ += '[';
    num(v.x()).raw(",").num(v.y()).raw(",").num(v.z());
    out_ += ']';
    return *this;
  }
  FrameWriter& command(const vehicle::Command& c) {
    raw("{\"roll\":").num(c.roll_rad).raw(",\"pitch\":").num(c.pitch_rad).raw(",\"yaw_rate\":");
    return num(c.yaw_rate_radps).raw(",\"thrust\":").num(c.thrust_n).raw("}");
  }
  FrameWriter& raw(const char* text) {
    out_ += text;
    return *this;
  }
  void end() { out_ += '}'; }

 private:
  std::string& out_;
  bool first_ = true;
};

void appendFrame(std::string& out, const Frame& f) {
  FrameWriter w(out);
  w.key("tick").integer(f.tick).key("t").num(f.t_s);
  w.key("position").vec(f.p_WB).key("velocity").vec(f.v_WB_W).key("attitude_rpy").vec(f.rpy_rad);
  w.key("pilot").command(f.pilot).key("avoidance").command(f.avoidance).key("total").command(f.total);
  w.key("pilot_raw").raw("[").num(f.pilot_raw[0]).raw(",").num(f.pilot_raw[1]).raw(",").num(f.pilot_raw[2]);
  w.raw(",").num(f.pilot_raw[3]).raw("]");
  w.key("pilot_connected").boolean(f.pilot_connected).key("sensor_valid").boolean(f.sensor_valid);
  w.key("f_rep").vec(f.F_rep_B).key("f_capped").vec(f.F_capped_B);
  w.key("n_points").integer(static_cast<long long>(f.n_points));
  w.key("n_in_soi").integer(static_cast<long long>(f.n_in_soi));
  w.key("n_nonfinite").integer(static_cast<long long>(f.n_nonfinite));
  w.key("closest_point").optional(f.closest_point_m).key("clearance").optional(f.clearance_m);
  w.key("in_contact").boolean(f.in_contact);
  if (f.F_rep_C) w.key("f_rep_optical").vec(*f.F_rep_C);
  if (f.control_C) w.key("control_optical").vec(*f.control_C);
  w.end();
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
          {"disagreement", m.disagreement},
          {"force_sign_reversals", m.force_sign_reversals},
          {"bounces", m.bounces},
          {"standoff", optionalJson(m.standoff_m)},
          {"completion_time", optionalJson(m.completion_time_s)},
          {"airway_deviation", optionalJson(m.airway_deviation_m)}};
}

json summaryJson(const Summary& s) {
  json stop = nullptr;
  if (s.stop) {
    stop = {{"t", s.stop->t_s},
            {"speed", s.stop->speed_mps},
            {"stopped", s.stop->stopped},
            {"position", vec3Json(s.stop->p_WB)},
            {"clearance", s.stop->clearance_m},
            {"closest_point", s.stop->closest_point_m}};
  }
  return {{"status", s.status},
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
          {"metrics", metricsJson(s.metrics)}};
}

}  // namespace

namespace detail {

nlohmann::json headerJson(const Session& s) {
  return {{"format", kSessionFormat},
          {"format_version", kSessionFormatVersion},
          {"software_version", s.software_version},
          {"software_commit", s.software_commit},
          {"created_utc", s.created_utc},
          {"participant", s.participant},
          {"condition", s.condition},
          {"scenario_path", s.scenario_path},
          {"replay_of", s.replay_of},
          {"overrides", s.overrides},
          {"sensor", s.sensor},
          {"pilot", s.pilot},
          {"input_device", {{"name", s.input_device_name}, {"guid", s.input_device_guid}, {"mapping", s.input_mapping}}},
          {"seed", s.scenario.seed},
          {"rates", {{"physics_hz", s.scenario.physics_hz}, {"control_hz", s.scenario.control_hz}}},
          {"scenario", json::parse(scenarioJson(s.scenario))}};
}

std::string frameLine(const Frame& f) {
  std::string out;
  appendFrame(out, f);
  return out;
}

std::string eventLine(const Event& e) {
  return json{{"tick", e.tick}, {"t", e.t_s}, {"type", e.type}, {"detail", e.detail}}.dump();
}

}  // namespace detail

std::string sessionJson(const Session& s) {
  const json header = detail::headerJson(s);
  // One frame and one event per line: the file stays greppable and diffable.
  std::string out = "{\n\"header\": " + header.dump(1) + ",\n\"frames\": [";
  out.reserve(out.size() + 1024 * s.frames.size());  // ~940 bytes a frame: one allocation
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    out += i ? ",\n" : "\n";
    appendFrame(out, s.frames[i]);
  }
  out += "\n],\n\"events\": [";
  for (std::size_t i = 0; i < s.events.size(); ++i) out += (i ? ",\n" : "\n") + detail::eventLine(s.events[i]);
  out += "\n],\n\"summary\": " + summaryJson(s.summary).dump(1) + "\n}\n";
  return out;
}

std::string frameText(const Frame& f) { return detail::frameLine(f); }

std::string frameDifference(const Frame& a, const Frame& b) {
  const std::string ta = detail::frameLine(a), tb = detail::frameLine(b);
  if (ta == tb) return {};
  const json ja = json::parse(ta), jb = json::parse(tb);
  for (const auto& [key, value] : ja.items()) {
    if (jb[key].dump() != value.dump()) return key + ": recorded " + value.dump() + ", replayed " + jb[key].dump();
  }
  return "frame text differs";
}

void writeSession(const Session& session, const std::string& path) {
  writeFileAtomically(path, sessionJson(session));
}

}  // namespace pav::recordings

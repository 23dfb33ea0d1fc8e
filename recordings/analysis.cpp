#include "recordings/analysis.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

namespace pav::recordings {
namespace {

using nlohmann::json;

std::optional<double> fromInt(int v) { return static_cast<double>(v); }

constexpr MetricDef kMetrics[] = {
    {"min_separation", "m", [](const Metrics& m) { return m.min_separation_m; }},
    {"min_ttc", "s", [](const Metrics& m) { return m.min_ttc_s; }},
    {"time_below_clearance", "s", [](const Metrics& m) { return std::optional<double>(m.time_below_clearance_s); }},
    {"collisions", "count", [](const Metrics& m) { return fromInt(m.collisions); }},
    {"stick_rms_roll", "full scale", [](const Metrics& m) { return std::optional<double>(m.stick_rms_roll); }},
    {"stick_rms_pitch", "full scale", [](const Metrics& m) { return std::optional<double>(m.stick_rms_pitch); }},
    {"stick_reversal_rate", "1/s", [](const Metrics& m) { return std::optional<double>(m.stick_reversal_rate_hz); }},
    {"assist_share", "fraction", [](const Metrics& m) { return std::optional<double>(m.assist_share); }},
    {"disagreement", "fraction", [](const Metrics& m) { return std::optional<double>(m.disagreement); }},
    {"force_sign_reversals", "count", [](const Metrics& m) { return fromInt(m.force_sign_reversals); }},
    {"bounces", "count", [](const Metrics& m) { return fromInt(m.bounces); }},
    {"standoff", "m", [](const Metrics& m) { return m.standoff_m; }},
    {"completion_time", "s", [](const Metrics& m) { return m.completion_time_s; }},
    {"airway_deviation", "m", [](const Metrics& m) { return m.airway_deviation_m; }},
};

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string cell(const std::optional<double>& v) { return v ? num(*v) : ""; }

// CSV quoting for free text (participant ids, paths).
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

json optionalJson(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }

}  // namespace

std::span<const MetricDef> metricDefs() { return kMetrics; }

std::vector<ConditionStats> byCondition(std::span<const AnalyzedSession> sessions) {
  std::map<std::string, std::vector<const AnalyzedSession*>> groups;
  for (const auto& s : sessions) groups[s.condition].push_back(&s);
  std::vector<ConditionStats> out;
  for (const auto& [condition, members] : groups) {
    ConditionStats st;
    st.condition = condition;
    st.n_sessions = members.size();
    for (const auto& def : metricDefs()) {
      std::vector<double> values;
      for (const auto* s : members) {
        if (auto v = def.get(s->metrics); v && std::isfinite(*v)) values.push_back(*v);
      }
      st.n_defined.push_back(values.size());
      if (values.empty()) {
        st.mean.emplace_back();
        st.sd.emplace_back();
        continue;
      }
      double mean = 0;
      for (double v : values) mean += v;
      mean /= static_cast<double>(values.size());
      st.mean.emplace_back(mean);
      if (values.size() < 2) {
        st.sd.emplace_back();  // a standard deviation needs two sessions
        continue;
      }
      double ss = 0;
      for (double v : values) ss += (v - mean) * (v - mean);
      st.sd.emplace_back(std::sqrt(ss / static_cast<double>(values.size() - 1)));
    }
    out.push_back(std::move(st));
  }
  return out;
}

std::string analysisTable(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-24s %-14s", "metric [unit]", "");
  out += buf;
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    std::snprintf(buf, sizeof buf, "          #%2zu", i + 1);
    out += buf;
  }
  for (const auto& st : stats) {
    std::snprintf(buf, sizeof buf, " %22s", (st.condition.empty() ? "(no condition)" : st.condition).substr(0, 22).c_str());
    out += buf;
  }
  out += "\n";
  for (std::size_t k = 0; k < metricDefs().size(); ++k) {
    const auto& def = metricDefs()[k];
    char unit[40];
    std::snprintf(unit, sizeof unit, "[%s]", def.unit);
    std::snprintf(buf, sizeof buf, "%-24s %-14s", def.name, unit);
    out += buf;
    for (const auto& s : sessions) {
      char value[32] = "n/a";
      if (const auto v = def.get(s.metrics)) std::snprintf(value, sizeof value, "%.4g", *v);
      std::snprintf(buf, sizeof buf, " %12s", value);
      out += buf;
    }
    for (const auto& st : stats) {
      char ms[64] = "n/a";
      if (st.mean[k]) {
        if (st.sd[k]) std::snprintf(ms, sizeof ms, "%.4g +- %.3g", *st.mean[k], *st.sd[k]);
        else std::snprintf(ms, sizeof ms, "%.4g", *st.mean[k]);
      }
      std::snprintf(buf, sizeof buf, " %22s", ms);
      out += buf;
    }
    out += "\n";
  }
  out += "\n";
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    std::snprintf(buf, sizeof buf, "#%zu %s (participant %s, condition %s, %s)\n", i + 1, sessions[i].path.c_str(),
                  sessions[i].participant.empty() ? "-" : sessions[i].participant.c_str(),
                  sessions[i].condition.empty() ? "-" : sessions[i].condition.c_str(), sessions[i].status.c_str());
    out += buf;
  }
  for (const auto& st : stats) {
    std::snprintf(buf, sizeof buf, "condition %s: %zu sessions (mean +- sd, sd over n-1)\n",
                  st.condition.empty() ? "(none)" : st.condition.c_str(), st.n_sessions);
    out += buf;
  }
  return out;
}

std::string analysisCsv(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats) {
  std::string out = "kind,session,participant,condition,status,n";
  for (const auto& def : metricDefs()) out += std::string(",") + def.name;
  out += "\n";
  for (const auto& s : sessions) {
    for (const std::string& part : {std::string("session"), quoted(s.path), quoted(s.participant), quoted(s.condition),
                                    s.status, std::string("1")}) {
      out.append(part).append(",");
    }
    out.pop_back();
    for (const auto& def : metricDefs()) out.append(",").append(cell(def.get(s.metrics)));
    out += "\n";
  }
  for (const auto& st : stats) {
    for (const char* kind : {"mean", "sd"}) {
      out.append(kind).append(",,,").append(quoted(st.condition)).append(",,").append(std::to_string(st.n_sessions));
      const auto& values = std::string_view(kind) == "mean" ? st.mean : st.sd;
      for (const auto& v : values) out.append(",").append(cell(v));
      out += "\n";
    }
  }
  return out;
}

std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats) {
  json units = json::object();
  for (const auto& def : metricDefs()) units[def.name] = def.unit;
  json js = json::array();
  for (const auto& s : sessions) {
    json metrics = json::object();
    for (const auto& def : metricDefs()) metrics[def.name] = optionalJson(def.get(s.metrics));
    js.push_back({{"path", s.path}, {"participant", s.participant}, {"condition", s.condition},
                  {"status", s.status}, {"metrics", metrics}});
  }
  json jc = json::array();
  for (const auto& st : stats) {
    json mean = json::object(), sd = json::object(), n = json::object();
    for (std::size_t k = 0; k < metricDefs().size(); ++k) {
      mean[metricDefs()[k].name] = optionalJson(st.mean[k]);
      sd[metricDefs()[k].name] = optionalJson(st.sd[k]);
      n[metricDefs()[k].name] = st.n_defined[k];
    }
    jc.push_back({{"condition", st.condition}, {"n_sessions", st.n_sessions}, {"n_defined", n}, {"mean", mean}, {"sd", sd}});
  }
  return json{{"units", units}, {"sessions", js}, {"conditions", jc}}.dump(2) + "\n";
}

std::string framesCsv(const Session& s) {
  std::string out =
      "t,tick,x,y,z,vx,vy,vz,roll,pitch,yaw,"
      "pilot_roll,pilot_pitch,pilot_yaw_rate,pilot_thrust,raw_roll,raw_pitch,raw_yaw,raw_throttle,"
      "assist_roll,assist_pitch,assist_thrust,total_roll,total_pitch,total_yaw_rate,total_thrust,"
      "f_rep_x,f_rep_y,f_rep_z,f_capped_x,f_capped_y,f_capped_z,n_points,n_in_soi,n_nonfinite,"
      "closest_point,clearance,in_contact,pilot_connected,sensor_valid\n";
  out.reserve(out.size() + s.frames.size() * 400);
  double last_t = -std::numeric_limits<double>::infinity();
  for (const auto& f : s.frames) {
    if (!(f.t_s > last_t)) continue;  // a strictly increasing time column (PlotJuggler, pandas indexes)
    last_t = f.t_s;
    auto add = [&](double v) { out.append(num(v)).append(","); };
    add(f.t_s);
    out.append(std::to_string(f.tick)).append(",");
    for (const auto* v : {&f.p_WB, &f.v_WB_W, &f.rpy_rad}) add((*v)[0]), add((*v)[1]), add((*v)[2]);
    add(f.pilot.roll_rad), add(f.pilot.pitch_rad), add(f.pilot.yaw_rate_radps), add(f.pilot.thrust_n);
    for (double r : f.pilot_raw) add(r);
    add(f.avoidance.roll_rad), add(f.avoidance.pitch_rad), add(f.avoidance.thrust_n);
    add(f.total.roll_rad), add(f.total.pitch_rad), add(f.total.yaw_rate_radps), add(f.total.thrust_n);
    for (const auto* v : {&f.F_rep_B, &f.F_capped_B}) add((*v)[0]), add((*v)[1]), add((*v)[2]);
    for (std::size_t n : {f.n_points, f.n_in_soi, f.n_nonfinite}) out.append(std::to_string(n)).append(",");
    out.append(cell(f.closest_point_m)).append(",").append(cell(f.clearance_m)).append(",");
    out.append(f.in_contact ? "1," : "0,").append(f.pilot_connected ? "1," : "0,").append(f.sensor_valid ? "1\n" : "0\n");
  }
  return out;
}

}  // namespace pav::recordings

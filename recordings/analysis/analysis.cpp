#include "recordings/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>

#include "core/text.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/compressed_file.hpp"
#include "recordings/session/csv.hpp"
#include "recordings/session/frame_fields.hpp"

namespace pav::recordings {
namespace {

using nlohmann::json;

std::optional<double> fromInt(int v) {
  return static_cast<double>(v);
}

constexpr MetricDef kMetrics[] = {
    {"min_separation", "m", [](const Metrics& m) { return m.min_separation_m; }},
    {"min_ttc", "s", [](const Metrics& m) { return m.min_ttc_s; }},
    {"time_below_clearance", "s",
     [](const Metrics& m) { return std::optional<double>(m.time_below_clearance_s); }},
    {"collisions", "count", [](const Metrics& m) { return fromInt(m.collisions); }},
    {"stick_rms_roll", "full scale",
     [](const Metrics& m) { return std::optional<double>(m.stick_rms_roll); }},
    {"stick_rms_pitch", "full scale",
     [](const Metrics& m) { return std::optional<double>(m.stick_rms_pitch); }},
    {"stick_reversal_rate", "1/s",
     [](const Metrics& m) { return std::optional<double>(m.stick_reversal_rate_hz); }},
    {"assist_share", "fraction", [](const Metrics& m) { return std::optional<double>(m.assist_share); }},
    {"disagreement", "fraction", [](const Metrics& m) { return m.disagreement; }},
    {"force_sign_reversals", "count", [](const Metrics& m) { return fromInt(m.force_sign_reversals); }},
    {"bounces", "count", [](const Metrics& m) { return fromInt(m.bounces); }},
    {"standoff", "m", [](const Metrics& m) { return m.standoff_m; }},
    {"completion_time", "s", [](const Metrics& m) { return m.completion_time_s; }},
};

std::optional<double> fromIntIf(bool defined, int v) {
  return defined ? std::optional<double>(v) : std::nullopt;
}
std::optional<double> fromDoubleIf(bool defined, double v) {
  return defined ? std::optional<double>(v) : std::nullopt;
}

using AM = AirspaceMetrics;
constexpr AirspaceMetricDef kAirspaceMetrics[] = {
    {"airway_deviation_rms", "m", [](const AM& m) { return m.airway_deviation_rms_m; }},
    {"airway_deviation_max", "m", [](const AM& m) { return m.airway_deviation_max_m; }},
    {"airway_time_outside", "s",
     [](const AM& m) { return fromDoubleIf(m.has_airways, m.time_outside_airway_s); }},
    {"airway_exits", "count", [](const AM& m) { return fromIntIf(m.has_airways, m.airway_exits); }},
    {"gates", "count", [](const AM& m) { return fromIntIf(m.gates > 0, m.gates); }},
    {"gates_passed", "count", [](const AM& m) { return fromIntIf(m.gates > 0, m.gates_passed); }},
    {"gates_missed", "count", [](const AM& m) { return fromIntIf(m.gates > 0, m.gates_missed); }},
    {"gates_in_order", "count", [](const AM& m) { return fromIntIf(m.gates > 0, m.gates_in_order); }},
    {"geofence_violations", "count",
     [](const AM& m) { return fromIntIf(m.has_geofences, m.geofence_violations); }},
    {"geofence_time", "s", [](const AM& m) { return fromDoubleIf(m.has_geofences, m.geofence_time_s); }},
    {"geofence_max_depth", "m",
     [](const AM& m) { return fromDoubleIf(m.has_geofences, m.geofence_max_depth_m); }},
    {"los_count", "count", [](const AM& m) { return fromIntIf(m.has_traffic, m.los_count); }},
    {"los_time", "s", [](const AM& m) { return fromDoubleIf(m.has_traffic, m.los_time_s); }},
    {"traffic_min_separation", "m", [](const AM& m) { return m.min_traffic_separation_m; }},
    {"los_max_intrusion", "fraction",
     [](const AM& m) {
       return m.has_traffic ? std::optional<double>(m.max_intrusion.value_or(0.0)) : std::nullopt;
     }},
    {"conflicts", "count", [](const AM& m) { return fromIntIf(m.has_traffic, m.conflicts); }},
    {"route_flown", "m", [](const AM& m) { return m.route_flown_m; }},
    {"route_ideal", "m", [](const AM& m) { return m.route_ideal_m; }},
    {"route_efficiency", "fraction", [](const AM& m) { return m.route_efficiency; }},
    {"route_time", "s", [](const AM& m) { return m.route_time_s; }},
    {"route_ideal_time", "s", [](const AM& m) { return m.route_ideal_time_s; }},
    {"landed_on_destination", "0/1", [](const AM& m) { return m.landed_on_destination; }},
    {"touchdown_speed", "m/s", [](const AM& m) { return m.touchdown_speed_mps; }},
    {"landing_offset", "m", [](const AM& m) { return m.landing_offset_m; }},
    {"takeoff_time", "s", [](const AM& m) { return m.takeoff_time_s; }},
    {"landings", "count", [](const AM& m) { return fromIntIf(m.has_vertiports, m.landings); }},
    {"hard_landings", "count", [](const AM& m) { return fromIntIf(m.has_vertiports, m.hard_landings); }},
};

using CS = haptics::CueStats;
constexpr CueMetricDef kCueMetrics[] = {
    {"cue_mean_abs_roll", "full scale", [](const CS& c) { return std::optional<double>(c.mean_abs[0]); }},
    {"cue_mean_abs_pitch", "full scale", [](const CS& c) { return std::optional<double>(c.mean_abs[1]); }},
    {"cue_mean_abs_throttle", "full scale", [](const CS& c) { return std::optional<double>(c.mean_abs[2]); }},
    {"cue_max_abs_roll", "full scale", [](const CS& c) { return std::optional<double>(c.max_abs[0]); }},
    {"cue_max_abs_pitch", "full scale", [](const CS& c) { return std::optional<double>(c.max_abs[1]); }},
    {"cue_max_abs_throttle", "full scale", [](const CS& c) { return std::optional<double>(c.max_abs[2]); }},
    {"cue_intensity_mean", "full scale", [](const CS& c) { return std::optional<double>(c.mean_intensity); }},
    {"cue_intensity_max", "full scale", [](const CS& c) { return std::optional<double>(c.max_intensity); }},
    {"cue_time_active", "s", [](const CS& c) { return std::optional<double>(c.time_active_s); }},
    {"cue_time_saturated", "s", [](const CS& c) { return std::optional<double>(c.time_saturated_s); }},
    {"cue_sign_reversals", "count",
     [](const CS& c) { return std::optional<double>(c.sign_reversals_total); }},
};

// The NASA-TLX answered after the session (recordings/session/tlx.hpp): the scores, then the subscales.
using TD = std::optional<double> (*)(const Tlx&);
template <std::size_t I>
std::optional<double> tlxScale(const Tlx& t) {
  return static_cast<double>(t.ratings[I]);
}
constexpr std::pair<const char*, TD> kTlxColumns[] = {
    {"tlx_raw", [](const Tlx& t) { return std::optional<double>(tlxRaw(t.ratings)); }},
    {"tlx_weighted",
     [](const Tlx& t) {
       return t.weights ? std::optional<double>(tlxWeighted(t.ratings, *t.weights)) : std::nullopt;
     }},
    {"tlx_mental", tlxScale<0>},
    {"tlx_physical", tlxScale<1>},
    {"tlx_temporal", tlxScale<2>},
    {"tlx_performance", tlxScale<3>},
    {"tlx_effort", tlxScale<4>},
    {"tlx_frustration", tlxScale<5>},
};

// The SAGAT probes asked during the session (recordings/session/sagat.hpp): the share answered right, over
// every query, then per query.
using SD = std::optional<double> (*)(const Sagat&);
template <SagatQuery Q>
std::optional<double> sagatOf(const Sagat& s) {
  return sagatScore(s, Q);
}
constexpr std::pair<const char*, SD> kSagatColumns[] = {
    {"sagat_score", [](const Sagat& s) { return sagatScore(s); }},
    {"sagat_obstacle", sagatOf<SagatQuery::kObstacle>},
    {"sagat_traffic", sagatOf<SagatQuery::kTraffic>},
    {"sagat_gate", sagatOf<SagatQuery::kGate>},
    {"sagat_altitude", sagatOf<SagatQuery::kAltitude>},
};

std::string num(double v) {
  return std::isfinite(v) ? core::exactText(v) : std::string();
}

std::string cell(const std::optional<double>& v) {
  return v ? num(*v) : "";
}

// CSV quoting for free text (participant ids, paths).

json optionalJson(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

}  // namespace

std::span<const MetricDef> metricDefs() {
  return kMetrics;
}

std::span<const AirspaceMetricDef> airspaceMetricDefs() {
  return kAirspaceMetrics;
}

std::span<const CueMetricDef> cueMetricDefs() {
  return kCueMetrics;
}

void setFactors(AnalyzedSession& a, const Session& h) {
  a.participant = h.participant;
  a.condition = h.condition;
  a.assist = h.scenario.assist;
  a.assist_mode = assistModeName(h.scenario);
  a.haptics = h.haptics;
  a.task = h.scenario.name;
  if (!h.lesson_path.empty()) {
    const auto j = json::parse(h.lesson_json, nullptr, false);
    a.task = j.is_object() && j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>()
                                                                          : h.lesson_path;
  }
  a.seed = h.scenario.seed;
  a.position = h.study ? h.study->position : std::nullopt;
}

namespace {
constexpr std::size_t kA = std::size(kMetrics), kB = kA + std::size(kAirspaceMetrics),
                      kT = kB + std::size(kCueMetrics), kS = kT + std::size(kTlxColumns),
                      kC = kS + std::size(kSagatColumns);
}  // namespace

std::size_t analysisColumnCount() {
  return kC;
}

const char* analysisColumnName(std::size_t k) {
  if (k >= kS) return kSagatColumns[k - kS].first;
  if (k >= kT) return kTlxColumns[k - kT].first;
  return k < kA ? kMetrics[k].name : k < kB ? kAirspaceMetrics[k - kA].name : kCueMetrics[k - kB].name;
}

const char* analysisColumnUnit(std::size_t k) {
  if (k >= kS) return "share";
  if (k >= kT) return "0-100";
  return k < kA ? kMetrics[k].unit : k < kB ? kAirspaceMetrics[k - kA].unit : kCueMetrics[k - kB].unit;
}

std::optional<double> analysisColumnValue(std::size_t k, const AnalyzedSession& s) {
  if (k >= kC) return std::nullopt;
  if (!s.columns.empty()) return k < s.columns.size() ? s.columns[k] : std::nullopt;
  if (k < kA) return kMetrics[k].get(s.metrics);
  if (k < kB) return s.airspace ? kAirspaceMetrics[k - kA].get(*s.airspace) : std::nullopt;
  if (k >= kS) return s.sagat ? kSagatColumns[k - kS].second(*s.sagat) : std::nullopt;
  if (k >= kT) return s.tlx ? kTlxColumns[k - kT].second(*s.tlx) : std::nullopt;
  return s.cues ? kCueMetrics[k - kB].get(*s.cues) : std::nullopt;
}

std::size_t analysisColumnIndex(const std::string& name) {
  for (std::size_t k = 0; k < kC; ++k)
    if (name == analysisColumnName(k)) return k;
  return kC;
}

std::optional<RecordedOutcome> readRecordedOutcome(const std::string& path) {
  // The summary is the file's last member, a few KB (sessionJson's tail); 256 KB hold it with room. A
  // compressed session holds it in a zstd frame of its own: the frames are not decompressed.
  std::string tail;
  try {
    tail = sessionTextTail(path, 256 << 10);
  } catch (const ConfigError&) {
    return std::nullopt;  // a corrupt file: its frames are read, and the reader names the damage
  }
  const auto at = tail.rfind("\n\"summary\": ");
  if (at == std::string::npos) return std::nullopt;
  const auto end = tail.rfind('}');  // the file's closing brace
  if (end == std::string::npos || end <= at) return std::nullopt;
  const json j = json::parse(tail.substr(at + 12, end - at - 12), nullptr, false);
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string() || !j.contains("outcome") ||
      !j["outcome"].is_string())
    return std::nullopt;
  return RecordedOutcome{j["status"].get<std::string>(), j["outcome"].get<std::string>()};
}

std::vector<std::string> conditionOrder(std::span<const AnalyzedSession> sessions,
                                        std::span<const std::string> order) {
  std::vector<std::string> out;
  const auto has = [&](const std::string& c) { return std::find(out.begin(), out.end(), c) != out.end(); };
  for (const auto& c : order)
    if (!has(c) &&
        std::any_of(sessions.begin(), sessions.end(), [&](const auto& s) { return s.condition == c; }))
      out.push_back(c);
  for (const auto& s : sessions)
    if (!has(s.condition)) out.push_back(s.condition);
  return out;
}

std::vector<ConditionStats> byCondition(std::span<const AnalyzedSession> sessions,
                                        std::span<const std::string> order) {
  std::map<std::string, std::vector<const AnalyzedSession*>> groups;
  for (const auto& s : sessions) groups[s.condition].push_back(&s);
  std::vector<ConditionStats> out;
  for (const auto& condition : conditionOrder(sessions, order)) {
    const auto& members = groups[condition];
    ConditionStats st;
    st.condition = condition;
    st.n_sessions = members.size();
    for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
      std::vector<double> values;
      for (const auto* s : members) {
        if (auto v = analysisColumnValue(k, *s); v && std::isfinite(*v)) values.push_back(*v);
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
  // A column per condition, labelled C1, C2, ... (named in the legend below): the table's width is set by
  // the conditions, and a long condition name does not widen (or get cut from) every column.
  std::snprintf(buf, sizeof buf, "%-24s %-12s", "metric", "[unit]");
  out += buf;
  for (std::size_t c = 0; c < stats.size(); ++c) {
    std::snprintf(buf, sizeof buf, " %24s", ("C" + std::to_string(c + 1)).c_str());
    out += buf;
  }
  out += "\n";
  for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
    if (std::none_of(stats.begin(), stats.end(), [&](const auto& st) { return st.n_defined[k] > 0; }))
      continue;  // defined in no session (no airspace, no cue law): not a row
    char unit[40];
    std::snprintf(unit, sizeof unit, "[%s]", analysisColumnUnit(k));
    std::snprintf(buf, sizeof buf, "%-24s %-12s", analysisColumnName(k), unit);
    out += buf;
    for (const auto& st : stats) {
      // Every mean says over how many of the condition's sessions the metric was defined.
      char ms[80];
      if (st.mean[k] && st.sd[k])
        std::snprintf(ms, sizeof ms, "%.4g +- %.3g (%zu/%zu)", *st.mean[k], *st.sd[k], st.n_defined[k],
                      st.n_sessions);
      else if (st.mean[k])
        std::snprintf(ms, sizeof ms, "%.4g (%zu/%zu)", *st.mean[k], st.n_defined[k], st.n_sessions);
      else
        std::snprintf(ms, sizeof ms, "n/a (0/%zu)", st.n_sessions);
      std::snprintf(buf, sizeof buf, " %24s", ms);
      out += buf;
    }
    out += "\n";
  }
  out += "(mean +- sd over the condition's sessions, sd over n-1; k/N: defined in k of its N sessions)\n";
  for (std::size_t c = 0; c < stats.size(); ++c) {
    std::snprintf(buf, sizeof buf, "C%zu = %s: %zu sessions\n", c + 1,
                  stats[c].condition.empty() ? "(no condition)" : stats[c].condition.c_str(),
                  stats[c].n_sessions);
    out += buf;
  }
  // The sessions one line each only for a handful: a study's folder lists its cells in study.sqlite.
  if (sessions.size() <= 12) {
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      const auto& a = sessions[i];
      out += "#" + std::to_string(i + 1) + " " + a.path + " (participant " +
             (a.participant.empty() ? "-" : a.participant) + ", condition " +
             (a.condition.empty() ? "-" : a.condition) + ", " + a.status + ")\n";
    }
  }
  return out;
}

namespace {
std::string factorCells(const AnalyzedSession& s) {
  return std::string(s.assist ? "1" : "0") + "," + csvField(s.assist_mode) + "," + csvField(s.haptics) + "," +
         csvField(s.task) + "," + std::to_string(s.seed) + "," +
         (s.position ? std::to_string(*s.position) : "");
}
}  // namespace

std::string analysisLongLead(const AnalyzedSession& s) {
  return csvField(s.path) + "," + csvField(s.participant) + "," + csvField(s.condition) + "," +
         factorCells(s);
}

std::string analysisCsv(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats) {
  std::string out =
      "kind,session,participant,condition,status,n,assist,assist_mode,haptics,task,seed,position";
  for (std::size_t k = 0; k < analysisColumnCount(); ++k) out += std::string(",") + analysisColumnName(k);
  out += "\n";
  for (const auto& s : sessions) {
    for (const std::string& part : {std::string("session"), csvField(s.path), csvField(s.participant),
                                    csvField(s.condition), s.status, std::string("1"), factorCells(s)}) {
      out.append(part).append(",");
    }
    out.pop_back();
    for (std::size_t k = 0; k < analysisColumnCount(); ++k)
      out.append(",").append(cell(analysisColumnValue(k, s)));
    out += "\n";
  }
  for (const auto& st : stats) {
    for (const char* kind : {"mean", "sd"}) {
      out.append(kind)
          .append(",,,")
          .append(csvField(st.condition))
          .append(",,")
          .append(std::to_string(st.n_sessions))
          .append(",,,,,,");
      const auto& values = std::string_view(kind) == "mean" ? st.mean : st.sd;
      for (const auto& v : values) out.append(",").append(cell(v));
      out += "\n";
    }
  }
  return out;
}

std::string analysisSessionsCsv(std::span<const AnalyzedSession> sessions) {
  return analysisCsv(sessions, {});
}

std::string analysisLongCsv(std::span<const AnalyzedSession> sessions) {
  std::string out =
      "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit\n";
  for (const auto& s : sessions) {
    const std::string lead = analysisLongLead(s);
    for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
      out.append(lead).append(",").append(analysisColumnName(k)).append(",");
      out.append(cell(analysisColumnValue(k, s)))
          .append(",")
          .append(csvField(analysisColumnUnit(k)))
          .append("\n");
    }
  }
  return out;
}

std::string analysisSummaryCsv(std::span<const ConditionStats> stats) {
  std::string out = "condition,metric,unit,n_defined,n_sessions,mean,sd\n";
  for (const auto& st : stats) {
    for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
      out.append(csvField(st.condition)).append(",").append(analysisColumnName(k)).append(",");
      out.append(csvField(analysisColumnUnit(k))).append(",").append(std::to_string(st.n_defined[k]));
      out.append(",").append(std::to_string(st.n_sessions)).append(",").append(cell(st.mean[k]));
      out.append(",").append(cell(st.sd[k])).append("\n");
    }
  }
  return out;
}

std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats) {
  json units = json::object();
  for (std::size_t k = 0; k < analysisColumnCount(); ++k)
    units[analysisColumnName(k)] = analysisColumnUnit(k);
  json js = json::array();
  for (const auto& s : sessions) {
    json metrics = json::object();
    for (std::size_t k = 0; k < analysisColumnCount(); ++k)
      metrics[analysisColumnName(k)] = optionalJson(analysisColumnValue(k, s));
    js.push_back({{"path", s.path},
                  {"participant", s.participant},
                  {"condition", s.condition},
                  {"status", s.status},
                  {"assist", s.assist},
                  {"assist_mode", s.assist_mode},
                  {"haptics", s.haptics},
                  {"task", s.task},
                  {"seed", s.seed},
                  {"position", s.position ? json(*s.position) : json(nullptr)},
                  {"metrics", metrics}});
  }
  json jc = json::array();
  for (const auto& st : stats) {
    json mean = json::object(), sd = json::object(), n = json::object();
    for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
      mean[analysisColumnName(k)] = optionalJson(st.mean[k]);
      sd[analysisColumnName(k)] = optionalJson(st.sd[k]);
      n[analysisColumnName(k)] = st.n_defined[k];
    }
    jc.push_back({{"condition", st.condition},
                  {"n_sessions", st.n_sessions},
                  {"n_defined", n},
                  {"mean", mean},
                  {"sd", sd}});
  }
  return json{{"units", units}, {"sessions", js}, {"conditions", jc}}.dump(2) + "\n";
}

namespace {

// The regularised incomplete beta function I_x(a, b) by its continued fraction (Lentz), as in Numerical
// Recipes.
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

double incompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaContinuedFraction(a, b, x) / a;
  return 1.0 - front * betaContinuedFraction(b, a, 1.0 - x) / b;
}

// The regularised lower incomplete gamma function P(a, x): its series below a + 1, its continued fraction
// (Lentz) above, as in Numerical Recipes.
double incompleteGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double lead = std::exp(-x + a * std::log(x) - std::lgamma(a));
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return sum * lead;
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-16) break;
  }
  return 1.0 - lead * h;
}

// The quantile of the gamma distribution (shape a, scale 1) at p, by bisection on P(a, x).
double gammaQuantile(double p, double a) {
  double lo = 0.0, hi = std::max(10.0, 10.0 * a);
  while (incompleteGammaP(a, hi) < p) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (incompleteGammaP(a, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string num4(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", *v);
  return b;
}

}  // namespace

double studentTCdf(double t, double df) {
  const double tail = 0.5 * incompleteBeta(0.5 * df, 0.5, df / (df + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

std::pair<double, double> poissonMeanCi95(double total, std::size_t n) {
  if (n == 0) return {0.0, 0.0};
  const double lo = total > 0.0 ? gammaQuantile(0.025, total) : 0.0;
  const double hi = gammaQuantile(0.975, total + 1.0);
  return {lo / static_cast<double>(n), hi / static_cast<double>(n)};
}

std::vector<std::optional<double>> holmAdjust(const std::vector<std::optional<double>>& p) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i] && std::isfinite(*p[i])) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return *p[a] < *p[b]; });
  std::vector<std::optional<double>> out(p.size());
  double running = 0.0;
  const double m = static_cast<double>(idx.size());
  for (std::size_t r = 0; r < idx.size(); ++r) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(r)) * *p[idx[r]]));
    out[idx[r]] = running;
  }
  return out;
}

std::pair<std::string, std::string> parseContrast(const std::string& text,
                                                  std::span<const std::string> conditions) {
  std::vector<std::pair<std::string, std::string>> found;
  const auto known = [&](const std::string& c) {
    return std::find(conditions.begin(), conditions.end(), c) != conditions.end();
  };
  for (std::size_t i = text.find('-'); i != std::string::npos; i = text.find('-', i + 1)) {
    const std::string b = text.substr(0, i), a = text.substr(i + 1);
    if (known(a) && known(b) && a != b) found.emplace_back(b, a);
  }
  if (found.size() == 1) return found.front();
  std::string list;
  for (const auto& c : conditions) list += (list.empty() ? "" : ", ") + c;
  throw std::invalid_argument(found.empty() ? "\"" + text + "\" is not B-A for two conditions of " + list
                                            : "\"" + text + "\" splits into B-A more than one way");
}

double studentTQuantile(double p, double df) {
  // Bisection on the CDF: monotone, and 200 halvings of [-1e4, 1e4] leave far less than a double's spacing.
  double lo = -1e4, hi = 1e4;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

std::size_t indexIn(const std::vector<std::string>& list, const std::string& v) {
  return static_cast<std::size_t>(std::find(list.begin(), list.end(), v) - list.begin());
}

// The pairs (a, b) of condition indices spec compares: d = b - a.
std::vector<std::pair<std::size_t, std::size_t>> contrastPairs(const ContrastSpec& spec,
                                                               const std::vector<std::string>& conditions) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  const std::size_t none = conditions.size();
  if (!spec.named.empty()) {
    for (const auto& [b, a] : spec.named) {
      if (indexIn(conditions, a) == none || indexIn(conditions, b) == none)
        throw std::invalid_argument("contrast " + b + "-" + a + ": no session has condition " +
                                    (indexIn(conditions, a) == none ? a : b));
      pairs.emplace_back(indexIn(conditions, a), indexIn(conditions, b));
    }
  } else if (spec.mode == "all") {
    for (std::size_t a = 0; a < conditions.size(); ++a)
      for (std::size_t b = a + 1; b < conditions.size(); ++b) pairs.emplace_back(a, b);
  } else if (spec.mode == "reference") {
    const std::size_t ref = spec.reference.empty() ? 0 : indexIn(conditions, spec.reference);
    if (ref == none)
      throw std::invalid_argument("reference " + spec.reference + ": no session has this condition");
    for (std::size_t b = 0; b < conditions.size(); ++b)
      if (b != ref) pairs.emplace_back(ref, b);
  } else {
    throw std::invalid_argument("contrasts \"" + spec.mode + "\": must be reference or all");
  }
  return pairs;
}

// Sum and count of each column's defined values per participant and condition.
struct CellMeans {
  std::size_t P, C;
  std::vector<double> sum;
  std::vector<std::size_t> cnt;
  std::size_t at(std::size_t k, std::size_t p, std::size_t c) const { return (k * P + p) * C + c; }
};

CellMeans cellMeans(std::span<const AnalyzedSession> sessions, const std::vector<std::string>& participants,
                    const std::vector<std::string>& conditions) {
  const std::size_t K = analysisColumnCount();
  CellMeans m{participants.size(), conditions.size(), {}, {}};
  m.sum.assign(K * m.P * m.C, 0.0);
  m.cnt.assign(m.sum.size(), 0);
  for (const auto& s : sessions) {
    const std::size_t p = indexIn(participants, s.participant), c = indexIn(conditions, s.condition);
    for (std::size_t k = 0; k < K; ++k) {
      if (const auto v = analysisColumnValue(k, s); v && std::isfinite(*v)) {
        m.sum[m.at(k, p, c)] += *v;
        ++m.cnt[m.at(k, p, c)];
      }
    }
  }
  return m;
}

// The paired t statistics of the differences d (mean set; the rest with n >= 2).
void pairedStatistics(PairedComparison& r, const std::vector<double>& d) {
  const double n = static_cast<double>(d.size());
  double m = 0.0;
  for (const double v : d) m += v;
  m /= n;
  r.mean_diff = m;
  if (d.size() < 2) return;
  double ss = 0.0;
  for (const double v : d) ss += (v - m) * (v - m);
  const double sd = std::sqrt(ss / (n - 1.0)), se = sd / std::sqrt(n);
  const double tc = studentTQuantile(0.975, n - 1.0);
  r.sd_diff = sd;
  r.se_diff = se;
  r.t_crit = tc;
  r.ci_low = m - tc * se;
  r.ci_high = m + tc * se;
  r.df = n - 1.0;
  // No spread: every participant differs by the same amount (often 0: a floor effect); t, p and d_z are
  // undefined rather than infinite.
  if (se > 1e-12 * std::max(1.0, std::fabs(m))) {
    r.t = m / se;
    r.p = std::min(1.0, 2.0 * (1.0 - studentTCdf(std::fabs(*r.t), n - 1.0)));
    r.d_z = m / sd;
  }
}

// Column k, condition a against b: per participant with both, the difference of their means.
PairedComparison comparison(const CellMeans& cells, std::size_t k, std::size_t a, std::size_t b,
                            const std::vector<std::string>& conditions) {
  PairedComparison r;
  r.metric = analysisColumnName(k);
  r.unit = analysisColumnUnit(k);
  r.condition_a = conditions[a];
  r.condition_b = conditions[b];
  std::vector<double> d;
  double sa = 0.0, sb = 0.0;
  for (std::size_t p = 0; p < cells.P; ++p) {
    const std::size_t ia = cells.at(k, p, a), ib = cells.at(k, p, b);
    if (cells.cnt[ia] == 0 || cells.cnt[ib] == 0) continue;
    const double ma = cells.sum[ia] / static_cast<double>(cells.cnt[ia]),
                 mb = cells.sum[ib] / static_cast<double>(cells.cnt[ib]);
    sa += ma;
    sb += mb;
    d.push_back(mb - ma);
  }
  r.n = d.size();
  if (d.empty()) return r;
  r.mean_a = sa / static_cast<double>(d.size());
  r.mean_b = sb / static_cast<double>(d.size());
  pairedStatistics(r, d);
  return r;
}

}  // namespace

std::vector<PairedComparison> withinSubject(std::span<const AnalyzedSession> sessions,
                                            std::span<const std::string> order, const ContrastSpec& spec) {
  const std::vector<std::string> conditions = conditionOrder(sessions, order);
  std::vector<std::string> participants;
  for (const auto& s : sessions)
    if (std::find(participants.begin(), participants.end(), s.participant) == participants.end())
      participants.push_back(s.participant);
  std::vector<PairedComparison> out;
  if (conditions.size() < 2) return out;
  const auto pairs = contrastPairs(spec, conditions);
  const CellMeans cells = cellMeans(sessions, participants, conditions);
  for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
    const std::size_t first = out.size();
    for (const auto& [a, b] : pairs) out.push_back(comparison(cells, k, a, b, conditions));
    if (std::all_of(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                    [](const auto& r) { return r.n == 0; })) {
      out.resize(first);  // a column no participant has in both conditions (no airspace, no cue law)
      continue;
    }
    std::vector<std::optional<double>> ps;
    for (std::size_t i = first; i < out.size(); ++i) ps.push_back(out[i].p);
    const auto adj = holmAdjust(ps);
    for (std::size_t i = first; i < out.size(); ++i) out[i].p_holm = adj[i - first];
  }
  return out;
}

std::string pairedTable(std::span<const PairedComparison> paired) {
  std::string out;
  char buf[512];
  bool any = false;
  std::string last_contrast_metric;
  for (const auto& r : paired) {
    if (r.n < 2 || !r.mean_diff) continue;
    if (!any) {
      out +=
          "\nwithin-subject: per participant B - A (each the mean over the participant's sessions of the "
          "condition);\nmean difference, its 95 % CI (t, n-1 df), Cohen's d_z (mean / sd of the "
          "differences), "
          "p (paired t, two-sided), p Holm-adjusted over the contrasts of the metric, n participants\n";
      std::snprintf(buf, sizeof buf, "%-24s %-12s %-34s %11s  %-23s %7s %8s %8s %3s\n", "metric", "[unit]",
                    "B - A", "diff", "95 % CI", "d_z", "p", "p_holm", "n");
      out += buf;
      any = true;
    }
    const auto p = [](const std::optional<double>& v) {
      if (!v) return std::string("-");
      char b[32];
      std::snprintf(b, sizeof b, *v < 0.001 ? "%.1e" : "%.4f", *v);
      return std::string(b);
    };
    std::snprintf(buf, sizeof buf, "%-24s %-12s %-34s %11s  [%9s, %9s] %7s %8s %8s %3zu\n", r.metric.c_str(),
                  std::string("[").append(r.unit).append("]").c_str(),
                  (r.condition_b + " - " + r.condition_a).c_str(), num4(r.mean_diff).c_str(),
                  num4(r.ci_low).c_str(), num4(r.ci_high).c_str(), r.d_z ? num4(r.d_z).c_str() : "-",
                  p(r.p).c_str(), p(r.p_holm).c_str(), r.n);
    out += buf;
  }
  return out;
}

namespace {

// The statistics of a comparison, in the order of pairedCsv's columns (and the keys of the JSON).
using PC = PairedComparison;
constexpr const char* kPairedNames[] = {"mean_a", "mean_b", "mean_diff", "sd_diff", "se_diff",
                                        "t_crit", "ci_low", "ci_high",   "t",       "df",
                                        "p",      "d_z",    "p_holm"};
constexpr std::optional<double> PC::*kPairedValues[] = {
    &PC::mean_a,  &PC::mean_b, &PC::mean_diff, &PC::sd_diff, &PC::se_diff, &PC::t_crit, &PC::ci_low,
    &PC::ci_high, &PC::t,      &PC::df,        &PC::p,       &PC::d_z,     &PC::p_holm};
static_assert(std::size(kPairedNames) == std::size(kPairedValues));

}  // namespace

std::string pairedCsv(std::span<const PairedComparison> paired) {
  std::string out = "metric,unit,condition_a,condition_b,n";
  for (const char* name : kPairedNames) out.append(",").append(name);
  out.append("\n");
  for (const auto& r : paired) {
    out.append(csvField(r.metric)).append(",").append(csvField(r.unit)).append(",");
    out.append(csvField(r.condition_a)).append(",").append(csvField(r.condition_b)).append(",");
    out.append(std::to_string(r.n));
    for (const auto value : kPairedValues) out.append(",").append(cell(r.*value));
    out.append("\n");
  }
  return out;
}

std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats,
                         std::span<const PairedComparison> paired) {
  json j = json::parse(analysisJson(sessions, stats));
  json jp = json::array();
  for (const auto& r : paired) {
    json row = {{"metric", r.metric},
                {"unit", r.unit},
                {"condition_a", r.condition_a},
                {"condition_b", r.condition_b},
                {"n", r.n}};
    for (std::size_t k = 0; k < std::size(kPairedValues); ++k)
      row[kPairedNames[k]] = optionalJson(r.*kPairedValues[k]);
    jp.push_back(row);
  }
  j["paired"] = jp;
  return j.dump(2) + "\n";
}

std::vector<SensitivityWarning> sensitivityCheck(std::span<const AnalyzedSession> sessions) {
  std::vector<SensitivityWarning> out;
  // Equal to rounding: the same flight computed twice in another order of sums differs in the 9th digit.
  const auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(a)); };
  const auto conditions = conditionOrder(sessions);
  for (std::size_t k = 0; k < analysisColumnCount(); ++k) {
    std::vector<std::pair<const AnalyzedSession*, double>> v;
    for (const auto& s : sessions)
      if (const auto x = analysisColumnValue(k, s); x && std::isfinite(*x)) v.emplace_back(&s, *x);
    const std::string name = analysisColumnName(k);
    // Columns that describe the task, not the flight (the route's gates and ideal length): constant by
    // design.
    if (v.size() < 2 || name == "gates" || name == "route_ideal" || name == "route_ideal_time") continue;
    if (std::all_of(v.begin(), v.end(), [&](const auto& e) { return same(e.second, v.front().second); })) {
      char b[160];
      std::snprintf(b, sizeof b, "%.4g in all %zu sessions where it is defined", v.front().second, v.size());
      out.push_back({name, "constant", b});
      continue;
    }
    // Blocks of one participant, task and seed: does the condition change the value in any?
    std::map<std::string, std::vector<std::pair<std::string, double>>> blocks, by_condition;
    for (const auto& [s, x] : v) {
      blocks[s->participant + '\x1f' + s->task + '\x1f' + std::to_string(s->seed)].emplace_back(s->condition,
                                                                                                x);
      by_condition[s->condition + '\x1f' + s->task + '\x1f' + std::to_string(s->seed)].emplace_back(
          s->participant, x);
    }
    const auto flat = [&](const std::vector<std::pair<std::string, double>>& b, bool& compared) {
      bool distinct_keys = false;
      for (const auto& e : b) distinct_keys = distinct_keys || e.first != b.front().first;
      compared = compared || distinct_keys;
      return std::all_of(b.begin(), b.end(), [&](const auto& e) { return same(e.second, b.front().second); });
    };
    std::map<std::string, bool> participant_flat;  // flat in every block of theirs that compares conditions
    for (const auto& [key, b] : blocks) {
      bool c = false;
      const bool f = flat(b, c);
      if (!c) continue;
      const std::string participant = key.substr(0, key.find('\x1f'));
      const auto it = participant_flat.try_emplace(participant, true).first;
      it->second = it->second && f;
    }
    std::size_t n_flat = 0;
    for (const auto& [p, f] : participant_flat) n_flat += f ? 1 : 0;
    if (conditions.size() >= 2 && !participant_flat.empty() && n_flat == participant_flat.size()) {
      out.push_back({name, "no condition effect",
                     "the same in every condition for each of the " + std::to_string(n_flat) +
                         " participants, per task and seed: the conditions cannot differ"});
      continue;
    }
    if (conditions.size() >= 2 && 2 * n_flat >= participant_flat.size() && n_flat > 0) {
      out.push_back({name, "no condition effect for most participants",
                     "the same in every condition for " + std::to_string(n_flat) + " of " +
                         std::to_string(participant_flat.size()) + " participants, per task and seed"});
      continue;
    }
    bool pc = false, all_flat = true;
    for (const auto& [key, b] : by_condition) {
      bool c = false;
      const bool f = flat(b, c);
      if (c) {
        pc = true;
        all_flat = all_flat && f;
      }
    }
    if (pc && all_flat) {
      out.push_back({name, "no participant effect",
                     "the same for every participant within each condition, per task and seed"});
    }
  }
  return out;
}

std::string sensitivityText(std::span<const SensitivityWarning> warnings) {
  std::string out;
  for (const auto& w : warnings)
    out += "warning: sensitivity: " + w.metric + ": " + w.kind + " (" + w.detail + ")\n";
  if (!out.empty())
    out +=
        "warning: sensitivity: these metrics cannot show a difference between the conditions here (a floor "
        "or "
        "ceiling effect): a harder scenario, more conflicts or other participants (docs/studies.md)\n";
  return out;
}

namespace {

// The CSV export as visitors of frame_fields.hpp. Columns: every field, in file order, except that the time
// comes first (plotting tools take the first column as the x axis); fields written only when set have
// columns when any frame has them; one column per extra name, in first-seen order.
struct CsvLayout {
  std::vector<std::string> present;      // keys of Presence::kWhenSet fields some frame has
  std::vector<std::string> extra_names;  // union over the frames, first-seen order
  bool has(const char* key) const { return std::find(present.begin(), present.end(), key) != present.end(); }
};

constexpr const char* kTimeKey = "t";

// Calls each field's visitor with the time first: pass 0 visits only the time, pass 1 the rest.
template <class V>
class TimeFirst {
 public:
  explicit TimeFirst(V& v) : v_(v) {}
  template <class T>
  void operator()(const FieldInfo& i, const T& value) {
    if ((std::string_view(i.key) == kTimeKey) == (pass == 0)) v_(i, value);
  }
  int pass = 0;

 private:
  V& v_;
};

template <class V>
void visitTimeFirst(const Frame& f, V& v) {
  TimeFirst<V> t(v);
  visitFields(f, t);
  t.pass = 1;
  visitFields(f, t);
}

class CsvScan {
 public:
  explicit CsvScan(CsvLayout& layout) : layout_(layout) {}
  template <class T>
  void operator()(const FieldInfo&, const T&) {}
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>& v) {
    if (v && i.presence == Presence::kWhenSet && !layout_.has(i.key)) layout_.present.emplace_back(i.key);
  }
  void operator()(const FieldInfo&, const std::vector<FrameExtra>& extra) {
    for (const auto& e : extra) {
      auto& names = layout_.extra_names;
      if (std::find(names.begin(), names.end(), e.name) == names.end()) names.push_back(e.name);
    }
  }

 private:
  CsvLayout& layout_;
};

class CsvHeader {
 public:
  explicit CsvHeader(const CsvLayout& layout) : layout_(layout) {}
  void operator()(const FieldInfo& i, const std::int64_t&) { names(i, {""}); }
  void operator()(const FieldInfo& i, const std::size_t&) { names(i, {""}); }
  void operator()(const FieldInfo& i, const double&) { names(i, {""}); }
  void operator()(const FieldInfo& i, const bool&) { names(i, {""}); }
  void operator()(const FieldInfo& i, const Eigen::Vector3d&) { names(i, {"_x", "_y", "_z"}); }
  void operator()(const FieldInfo& i, const vehicle::Command&) {
    names(i, {"_roll", "_pitch", "_yaw_rate", "_thrust"});
  }
  void operator()(const FieldInfo& i, const std::array<double, 4>&) { names(i, {"_0", "_1", "_2", "_3"}); }
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>&) {
    if (i.presence == Presence::kAlways || layout_.has(i.key)) (*this)(i, T{});
  }
  void operator()(const FieldInfo&, const std::vector<FrameExtra>&) {
    for (const auto& name : layout_.extra_names) {
      // A component's name that equals a frame column is told apart rather than duplicated.
      columns.push_back(std::find(columns.begin(), columns.end(), name) == columns.end() ? name
                                                                                         : "extra." + name);
      units.emplace_back("", "a session component's field (docs/runner.md)");
    }
  }
  std::vector<std::string> columns;
  std::vector<std::pair<std::string, std::string>> units;  // (unit, meaning) of each column

 private:
  void names(const FieldInfo& i, std::initializer_list<const char*> suffixes) {
    const std::size_t before = columns.size();
    namesOnly(i, suffixes);
    for (std::size_t k = before; k < columns.size(); ++k) units.emplace_back(i.unit, i.meaning);
  }
  void namesOnly(const FieldInfo& i, std::initializer_list<const char*> suffixes) {
    if (i.columns) {
      for (auto& c : core::splitAt(i.columns, ',')) columns.push_back(std::move(c));
      return;
    }
    for (const char* s : suffixes) columns.push_back(std::string(i.key) + s);
  }
  const CsvLayout& layout_;
};

template <class T>
constexpr std::size_t kColumns = 1;
template <>
constexpr std::size_t kColumns<Eigen::Vector3d> = 3;
template <>
constexpr std::size_t kColumns<vehicle::Command> = 4;
template <>
constexpr std::size_t kColumns<std::array<double, 4>> = 4;

class CsvRow {
 public:
  CsvRow(const CsvLayout& layout, std::string& out, double physics_hz = 0.0)
      : layout_(layout), out_(out), physics_hz_(physics_hz) {}
  void operator()(const FieldInfo&, const std::int64_t& v) {
    tick_ = v;
    put(std::to_string(v));
  }
  void operator()(const FieldInfo&, const std::size_t& v) { put(std::to_string(v)); }
  void operator()(const FieldInfo& i, const double& v) {
    // t is tick / physics_hz as the docs define it, not the recorded product tick * dt (0.17500000000000002).
    if (std::string_view(i.key) == kTimeKey && physics_hz_ > 0 && tick_) {
      put(num(static_cast<double>(*tick_) / physics_hz_));
      return;
    }
    put(num(v));
  }
  void operator()(const FieldInfo&, const bool& v) { put(v ? "1" : "0"); }
  void operator()(const FieldInfo&, const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) put(num(v[k]));
  }
  void operator()(const FieldInfo&, const vehicle::Command& c) {
    for (double v : {c.roll_rad, c.pitch_rad, c.yaw_rate_radps, c.thrust_n}) put(num(v));
  }
  void operator()(const FieldInfo&, const std::array<double, 4>& a) {
    for (double v : a) put(num(v));
  }
  template <class T>
  void operator()(const FieldInfo& i, const std::optional<T>& v) {
    if (i.presence == Presence::kWhenSet && !layout_.has(i.key)) return;
    if (v) {
      (*this)(i, *v);
      return;
    }
    for (std::size_t k = 0; k < kColumns<T>; ++k) put("");
  }
  void operator()(const FieldInfo&, const std::vector<FrameExtra>& extra) {
    for (const auto& name : layout_.extra_names) {
      const auto it =
          std::find_if(extra.begin(), extra.end(), [&](const FrameExtra& e) { return e.name == name; });
      put(it == extra.end() ? "" : cell(it->value));
    }
  }
  void endRow() { out_ += '\n'; }
  // The time column comes first, before the tick is visited: take the tick from the frame up front.
  void setTick(const Frame& f) { tick_ = f.tick; }

 private:
  void put(const std::string& text) {
    if (cells_++ > 0) out_ += ',';
    out_ += text;
  }
  const CsvLayout& layout_;
  std::string& out_;
  double physics_hz_;
  std::optional<std::int64_t> tick_;
  std::size_t cells_ = 0;
};

}  // namespace

struct FramesCsv::Layout : CsvLayout {};

FramesCsv::FramesCsv()
    : layout_(std::make_unique<Layout>()),
      scan_t_(-std::numeric_limits<double>::infinity()),
      row_t_(-std::numeric_limits<double>::infinity()) {}

FramesCsv::~FramesCsv() = default;

void FramesCsv::scan(const Frame& f) {
  // Rows: a strictly increasing time column (PlotJuggler, pandas indexes).
  if (!(f.t_s > scan_t_)) return;
  scan_t_ = f.t_s;
  CsvScan scan(*layout_);
  visitFields(f, scan);
}

std::string FramesCsv::header() const {
  CsvHeader header(*layout_);
  visitTimeFirst(Frame{}, header);
  std::string out;
  for (std::size_t k = 0; k < header.columns.size(); ++k) out.append(k ? "," : "").append(header.columns[k]);
  out += '\n';
  return out;
}

bool FramesCsv::row(const Frame& f, std::string& out) {
  if (!(f.t_s > row_t_)) return false;
  row_t_ = f.t_s;
  CsvRow row(*layout_, out, physics_hz_);
  row.setTick(f);
  visitTimeFirst(f, row);
  row.endRow();
  return true;
}

std::string FramesCsv::units() const {
  CsvHeader header(*layout_);
  visitTimeFirst(Frame{}, header);
  std::string out = "column,unit,meaning\n";
  for (std::size_t k = 0; k < header.columns.size(); ++k) {
    out.append(recordings::csvField(header.columns[k])).append(",");
    out.append(recordings::csvField(header.units[k].first)).append(",");
    out.append(recordings::csvField(header.units[k].second)).append("\n");
  }
  return out;
}

std::string framesCsv(const Session& s) {
  FramesCsv csv;
  csv.setPhysicsHz(s.scenario.physics_hz);
  for (const auto& f : s.frames) csv.scan(f);
  std::string out = csv.header();
  out.reserve(out.size() + s.frames.size() * 420);
  for (const auto& f : s.frames) csv.row(f, out);
  return out;
}

std::string framesUnitsCsv(const Session& s) {
  FramesCsv csv;
  for (const auto& f : s.frames) csv.scan(f);
  return csv.units();
}

double studentT975(std::size_t df) {
  static constexpr double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                      2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                      2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (df == 0) return std::numeric_limits<double>::quiet_NaN();
  if (df <= 30) return kTable[df - 1];
  const double z = 1.959963984540054, n = static_cast<double>(df);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

}  // namespace pav::recordings

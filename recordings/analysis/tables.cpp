#include "recordings/analysis/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <optional>

namespace pav::recordings {
namespace {

// printf into a string of any length (a session's path may be long).
[[gnu::format(printf, 1, 2)]] std::string format(const char* pattern, ...) {
  va_list args, again;
  va_start(args, pattern);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, pattern, args);
  va_end(args);
  std::string out(static_cast<std::size_t>(std::max(n, 0)), '\0');
  std::vsnprintf(out.data(), out.size() + 1, pattern, again);
  va_end(again);
  return out;
}

}  // namespace

std::string cueStatsTable(const std::vector<SessionCueStats>& sessions) {
  std::string out;
  char line[512];
  for (const auto& row : sessions) {
    const std::string& path = row.path;
    const haptics::CueStats& st = row.stats;
    if (out.empty()) {
      out =
          "\nhaptic cues (full scale; axes roll / pitch / throttle)\n"
          "session                         law        mean|cue|           max|cue|            intensity "
          "mean/max  active s  saturated s  sign reversals r/p/t\n";
    }
    std::snprintf(line, sizeof line,
                  "%-31s %-10s %.3f/%.3f/%.3f   %.3f/%.3f/%.3f   %.3f/%.3f         %8.2f  %11.2f  %d/%d/%d\n",
                  path.substr(path.size() > 31 ? path.size() - 31 : 0).c_str(), row.law.c_str(),
                  st.mean_abs[0], st.mean_abs[1], st.mean_abs[2], st.max_abs[0], st.max_abs[1], st.max_abs[2],
                  st.mean_intensity, st.max_intensity, st.time_active_s, st.time_saturated_s,
                  st.sign_reversals[0], st.sign_reversals[1], st.sign_reversals[2]);
    out += line;
  }
  return out;
}

std::string airspaceTable(const std::vector<std::pair<std::string, AirspaceMetrics>>& sessions) {
  const auto opt = [](const std::optional<double>& v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v ? *v : std::nan(""));
    return v ? std::string(b) : std::string("-");
  };
  std::string out;
  for (const auto& [p, m] : sessions) {
    if (out.empty()) {
      out =
          "\nairspace: gates passed/in order/missed of all; airway deviation RMS/max (m), time outside (s), "
          "exits; geofence violations, time (s), depth (m); route efficiency, time/ideal (s); LoS count, "
          "time (s), min separation (m), max intrusion; conflicts\n";
    }
    out += format(
        "%s: gates %d/%d/%d of %d; airway %s/%s m, %.1f s, %d exits; geofence %d, %.1f s, %.2f m; "
        "route %s, %s/%s s; LoS %d, %.1f s, %s m, %s; conflicts %d\n",
        p.c_str(), m.gates_passed, m.gates_in_order, m.gates_missed, m.gates,
        opt(m.airway_deviation_rms_m).c_str(), opt(m.airway_deviation_max_m).c_str(), m.time_outside_airway_s,
        m.airway_exits, m.geofence_violations, m.geofence_time_s, m.geofence_max_depth_m,
        opt(m.route_efficiency).c_str(), opt(m.route_time_s).c_str(), opt(m.route_ideal_time_s).c_str(),
        m.los_count, m.los_time_s, opt(m.min_traffic_separation_m).c_str(), opt(m.max_intrusion).c_str(),
        m.conflicts);
  }
  return out;
}

}  // namespace pav::recordings

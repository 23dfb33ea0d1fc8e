#include "recordings/session.hpp"

#include <nlohmann/json.hpp>

#include "recordings/atomic_file.hpp"
#include "recordings/params_json.hpp"

namespace pav::recordings {
namespace {

using detail::vec3Json;
using nlohmann::json;

json commandJson(const vehicle::Command& c) {
  return {{"roll", c.roll_rad}, {"pitch", c.pitch_rad}, {"yaw_rate", c.yaw_rate_radps}, {"thrust", c.thrust_n}};
}

// Absent values are null, never a number: analysis tools must not mistake them for data.
json optionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json frameJson(const Frame& f) {
  return {{"tick", f.tick},
          {"t", f.t_s},
          {"position", vec3Json(f.p_WB)},
          {"velocity", vec3Json(f.v_WB_W)},
          {"attitude_rpy", vec3Json(f.rpy_rad)},
          {"pilot", commandJson(f.pilot)},
          {"avoidance", commandJson(f.avoidance)},
          {"total", commandJson(f.total)},
          {"f_rep", vec3Json(f.F_rep_B)},
          {"f_capped", vec3Json(f.F_capped_B)},
          {"n_points", f.n_points},
          {"n_in_soi", f.n_in_soi},
          {"n_nonfinite", f.n_nonfinite},
          {"closest_point", optionalJson(f.closest_point_m)},
          {"clearance", optionalJson(f.clearance_m)},
          {"in_contact", f.in_contact}};
}

json summaryJson(const Summary& s) {
  json stop = nullptr;
  if (s.stop) {
    stop = {{"t", s.stop->t_s},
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
          {"final_position", vec3Json(s.final_position_W)}};
}

}  // namespace

std::string sessionJson(const Session& s) {
  const json header = {{"format", "pavtrainer-session"},
                       {"format_version", 0},
                       {"software_version", s.software_version},
                       {"software_commit", s.software_commit},
                       {"created_utc", s.created_utc},
                       {"scenario_path", s.scenario_path},
                       {"sensor", s.sensor},
                       {"seed", s.scenario.seed},
                       {"rates", {{"physics_hz", s.scenario.physics_hz}, {"control_hz", s.scenario.control_hz}}},
                       {"scenario", json::parse(scenarioJson(s.scenario))}};
  // One frame and one event per line: the file stays greppable and diffable.
  std::string out = "{\n\"header\": " + header.dump(1) + ",\n\"frames\": [";
  for (std::size_t i = 0; i < s.frames.size(); ++i) out += (i ? ",\n" : "\n") + frameJson(s.frames[i]).dump();
  out += "\n],\n\"events\": [";
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const auto& e = s.events[i];
    out += (i ? ",\n" : "\n") + json{{"tick", e.tick}, {"t", e.t_s}, {"type", e.type}, {"detail", e.detail}}.dump();
  }
  out += "\n],\n\"summary\": " + summaryJson(s.summary).dump(1) + "\n}\n";
  return out;
}

void writeSession(const Session& session, const std::string& path) {
  writeFileAtomically(path, sessionJson(session));
}

}  // namespace pav::recordings

#include "recordings/json/pilot_script.hpp"

#include <cmath>

#include "recordings/json/detail/json_read.hpp"

namespace pav::recordings {
namespace {

using detail::ObjectReader;
using detail::validated;
constexpr double kRadPerDeg = M_PI / 180.0;
constexpr const char* kChannels[4] = {"roll", "pitch", "yaw", "throttle"};

void readDegrees(ObjectReader& r, const char* key, double& rad, const char* rule = "") {
  double deg = rad / kRadPerDeg;
  r.number(key, deg, rule);
  rad = deg * kRadPerDeg;
}

// input::validate says "max_tilt = ... rad"; the file has degrees under another key: name what is written.
void readTilt(ObjectReader& r, double& rad) {
  double deg = rad / kRadPerDeg;  // readDegrees, with the check on the degrees as written
  r.number("max_tilt_deg", deg, ">0");
  rad = deg * kRadPerDeg;
  if (!(rad < 1.5)) r.fail("max_tilt_deg", deg, "must be in (0, 85.94) deg (below 1.5 rad)");
}

void readLoop(ObjectReader& r, input::VelocityLoop& l) {
  r.number("k_velocity", l.k_velocity_per_s, ">0");
  r.number("k_vertical", l.k_vertical_per_s, ">0");
  readTilt(r, l.max_tilt_rad);
  r.number("max_accel_up", l.max_accel_up_mps2, ">0");
}

std::string oneOf(ObjectReader& r, const char* key, const std::string& fallback,
                  std::initializer_list<const char*> allowed) {
  std::string v = fallback;
  r.string(key, v);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  }
  r.fail(key, v, "must be one of " + list);
}

input::TimelineParams readTimeline(ObjectReader& r) {
  input::TimelineParams p;
  const std::string kind = oneOf(r, "setpoint", "attitude", {"attitude", "velocity"});
  p.kind = kind == "attitude" ? input::SetpointKind::kAttitude : input::SetpointKind::kVelocity;
  const std::string interp = oneOf(r, "interpolation", "linear", {"step", "linear", "smooth"});
  p.interpolation = interp == "step"     ? input::Interpolation::kStep
                    : interp == "linear" ? input::Interpolation::kLinear
                                         : input::Interpolation::kSmooth;
  readLoop(r, p.loop);
  const auto& list = r.at("keyframes");
  if (!list.is_array() || list.empty()) r.fail("keyframes", list, "must be a non-empty array of keyframes");
  std::array<double, 4> carry{0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = r.fieldName("keyframes") + "[" + std::to_string(i) + "]";
    ObjectReader k(list[i], r.file(), at);
    input::Keyframe key;
    if (!k.has("t")) k.fail("t", "(missing)", "is required");
    k.number("t", key.t_s, ">=0");
    // A channel a keyframe leaves out keeps the value of the keyframe before.
    key.values = carry;
    if (p.kind == input::SetpointKind::kAttitude) {
      readDegrees(k, "roll_deg", key.values[0]);
      readDegrees(k, "pitch_deg", key.values[1]);
      readDegrees(k, "yaw_rate_dps", key.values[2]);
      if (i == 0 && !k.has("thrust")) k.fail("thrust", "(missing)", "is required in the first keyframe [N]");
      k.number("thrust", key.values[3], ">=0");
    } else {
      Eigen::Vector3d v(carry[0], carry[1], carry[2]);
      k.vec3("velocity", v);
      key.values = {v.x(), v.y(), v.z(), carry[3]};
      readDegrees(k, "yaw_rate_dps", key.values[3]);
    }
    k.finish();
    carry = key.values;
    p.keyframes.push_back(key);
  }
  validated(r.file(), "", [&] { input::validate(p); });
  return p;
}

input::AutopilotParams readAutopilot(ObjectReader& r) {
  input::AutopilotParams p;
  p.mode = oneOf(r, "path", "waypoints", {"waypoints", "airway"}) == "airway" ? input::PathMode::kAirway
                                                                              : input::PathMode::kWaypoints;
  const auto& list = r.at("waypoints");
  if (list.is_string() && list.get<std::string>() == "route") {
    // The scenario's route, filled in when the pilot meets its scenario; two placeholders pass validate().
    p.route_from_scenario = true;
    p.waypoints_W = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()};
  } else if (!list.is_array() || list.empty()) {
    r.fail("waypoints", list, "must be a non-empty array of [x, y, z] points, or \"route\" (the scenario's)");
  }
  for (std::size_t i = 0; !p.route_from_scenario && i < list.size(); ++i) {
    const auto& w = list[i];
    const std::string at = r.fieldName("waypoints") + "[" + std::to_string(i) + "]";
    if (!w.is_array() || w.size() != 3)
      throw ConfigError(r.file(), at, detail::excerpt(w), "must be an array of 3 numbers [m]");
    Eigen::Vector3d v;
    for (int j = 0; j < 3; ++j) {
      if (!w[j].is_number() || !std::isfinite(w[j].get<double>())) {
        throw ConfigError(r.file(), at, detail::excerpt(w), "must be an array of 3 finite numbers [m]");
      }
      v[j] = w[j].get<double>();
    }
    p.waypoints_W.push_back(v);
  }
  r.number("speed", p.speed_mps, ">0");
  r.number("acceptance_radius", p.acceptance_radius_m, ">0");
  r.number("k_position", p.k_position_per_s, ">0");
  r.number("k_heading", p.k_heading_per_s, ">=0");
  r.boolean("face_track", p.face_track);
  readLoop(r, p.loop);
  validated(r.file(), "", [&] { input::validate(p); });
  return p;
}

input::CarelessParams readCareless(ObjectReader& r) {
  input::CarelessParams p;
  if (!r.has("target")) r.fail("target", "(missing)", "is required [m]");
  r.vec3("target", p.target_W);
  r.number("speed", p.speed_mps, ">0");
  readTilt(r, p.max_tilt_rad);
  validated(r.file(), "", [&] { input::validate(p); });
  return p;
}

void readTask(ObjectReader& r, const std::string& type, input::ScriptSpec& s) {
  if (type == "timeline") {
    s.task = input::ScriptTask::kTimeline;
    s.timeline = readTimeline(r);
  } else if (type == "autopilot") {
    s.task = input::ScriptTask::kAutopilot;
    s.autopilot = readAutopilot(r);
  } else {
    s.task = input::ScriptTask::kCareless;
    s.careless = readCareless(r);
  }
}

input::OperatorParams readParticipant(const nlohmann::json& j, const std::string& file, std::size_t i) {
  ObjectReader r(j, file, "participants[" + std::to_string(i) + "]");
  input::OperatorParams p;
  p.id = std::to_string(i);
  p.id.insert(0, 1, 'p');  // not "p" + ...: GCC 12 warns falsely (-Wrestrict) on that inlined concatenation
  p.seed = 0;              // derived from the session seed unless given
  r.string("id", p.id);
  r.number("reaction_delay", p.reaction_delay_s, ">=0");
  r.number("neuromuscular_lag", p.neuromuscular_lag_s, ">=0");
  r.number("gain", p.gain, ">=0");
  r.number("remnant", p.remnant_std, ">=0");
  r.number("remnant_lag", p.remnant_lag_s, ">0");
  r.number("haptic_yield", p.haptic_yield, ">=0");
  if (r.has("seed")) {
    r.unsignedInteger("seed", p.seed);
    if (p.seed == 0) r.fail("seed", 0, "must be >= 1 (leave it out to derive it from the session seed)");
  }
  r.finish();
  validated(file, "", [&] { input::validate(p); });
  return p;
}

}  // namespace

std::string pilotScriptText(const std::string& path) {
  return detail::parseFile(path).dump();
}

input::ScriptSpec loadPilotScript(const std::string& path) {
  const nlohmann::json j = detail::parseFile(path);
  ObjectReader r(j, path, "");
  input::ScriptSpec s;
  r.string("name", s.name);
  std::string description;
  r.string("description", description);
  if (!r.has("type"))
    r.fail("type", "(missing)", "is required: \"timeline\", \"autopilot\", \"careless\" or \"operator\"");
  const std::string type = oneOf(r, "type", "", {"timeline", "autopilot", "careless", "operator"});
  if (type != "operator") {
    readTask(r, type, s);
  } else {
    s.human = true;
    auto task = r.child("task");
    if (!task.has("type"))
      task.fail("type", "(missing)", "is required: \"timeline\", \"autopilot\" or \"careless\"");
    readTask(task, oneOf(task, "type", "", {"timeline", "autopilot", "careless"}), s);
    task.finish();
    const auto& list = r.at("participants");
    if (!list.is_array() || list.empty())
      r.fail("participants", list, "must be a non-empty array of participants");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.participants.push_back(readParticipant(list[i], path, i));
      for (std::size_t k = 0; k < i; ++k) {
        if (s.participants[k].id == s.participants[i].id) {
          throw ConfigError(path, "participants[" + std::to_string(i) + "].id", s.participants[i].id,
                            "is used by another participant");
        }
      }
    }
  }
  r.finish();
  return s;
}

input::JoystickConfig loadStickConfig(const std::string& path) {
  const nlohmann::json j = detail::parseFile(path);
  ObjectReader r(j, path, "");
  int mode = 2;
  r.integer("mode", mode, 1, 2);
  input::JoystickConfig c = input::modeDefaults(mode);
  auto& s = c.shaping;
  if (r.has("axes")) {
    auto a = r.child("axes");
    for (std::size_t i = 0; i < 4; ++i) {
      if (!a.has(kChannels[i])) continue;
      std::string name;
      a.string(kChannels[i], name);
      const int axis = input::gamepadAxisFromName(name);
      if (axis < 0)
        a.fail(kChannels[i], name, "must be leftx, lefty, rightx, righty, lefttrigger or righttrigger");
      c.controller_axes[i] = axis;
    }
    a.finish();
  }
  if (r.has("raw_axes")) {
    auto a = r.child("raw_axes");
    for (std::size_t i = 0; i < 4; ++i) a.integer(kChannels[i], c.raw_axes[i], 0, 63);
    a.finish();
  }
  if (r.has("invert")) {
    auto a = r.child("invert");
    for (std::size_t i = 0; i < 4; ++i) {
      bool b = s.invert[i];
      a.boolean(kChannels[i], b);
      s.invert[i] = b;
    }
    a.finish();
  }
  if (r.has("expo")) {
    auto a = r.child("expo");
    for (std::size_t i = 0; i < 4; ++i) {
      a.number(kChannels[i], s.expo[i], ">=0");
      if (s.expo[i] > 1.0) a.fail(kChannels[i], s.expo[i], "must be in [0, 1]");
    }
    a.finish();
  }
  r.number("deadzone", s.deadzone, ">=0");
  if (s.deadzone > 0.5) r.fail("deadzone", s.deadzone, "must be in [0, 0.5]");
  s.throttle = oneOf(r, "throttle", s.throttle == input::ThrottleMode::kCentred ? "centred" : "absolute",
                     {"centred", "absolute"}) == "centred"
                   ? input::ThrottleMode::kCentred
                   : input::ThrottleMode::kAbsolute;
  readDegrees(r, "max_tilt_deg", s.max_tilt_rad, ">=0");
  readDegrees(r, "max_yaw_rate_dps", s.max_yaw_rate_radps, ">=0");
  if (r.has("calibration")) {
    auto a = r.child("calibration");
    for (std::size_t i = 0; i < 4; ++i) {
      if (!a.has(kChannels[i])) continue;
      auto ax = a.child(kChannels[i]);
      ax.number("min", s.calibration[i].min);
      ax.number("centre", s.calibration[i].centre);
      ax.number("max", s.calibration[i].max);
      ax.finish();
      const auto& cal = s.calibration[i];
      if (!(cal.min < cal.centre && cal.centre < cal.max)) {
        ax.fail("centre", cal.centre,
                "must lie strictly between min (" + std::to_string(cal.min) + ") and max (" +
                    std::to_string(cal.max) + ")");
      }
    }
    a.finish();
  }
  r.finish();
  validated(path, "", [&] { input::validate(c); });
  return c;
}

}  // namespace pav::recordings

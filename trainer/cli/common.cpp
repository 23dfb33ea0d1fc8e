#include "trainer/cli/common.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "recordings/scenario/config_error.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/view/hud.hpp"

namespace pav::cli {

using recordings::ConfigError;

void checkFiles(const std::vector<std::pair<std::string, std::string>>& inputs,
                const std::vector<recordings::OutputFile>& outputs, bool overwrite) {
  std::vector<std::string> paths;
  for (const auto& [option, path] : inputs) {
    if (path.empty()) continue;
    recordings::checkInputFile(option, path);
    paths.push_back(path);
  }
  recordings::checkOutputs(paths, outputs, overwrite);
}

void applySensor(recordings::Scenario& scenario, const std::string& sensor) {
  using T = recordings::SensorSpec::Type;
  if (sensor.empty()) return;
  T type;
  if (sensor == "points")
    type = T::kPoints;
  else if (sensor == "stereo")
    type = T::kStereo;
  else if (sensor == "depth")
    type = T::kDepth;
  else
    throw ConfigError("(command line)", "--sensor", sensor, "must be stereo, depth or points");
  // A camera captures at its own rate; a points scenario's "every control tick" (rate 0) would render and
  // match 200 times a second. The VI-Sensor of the paper gives stereo at 20 Hz.
  constexpr double kCameraRateHz = 20.0;
  if (type != T::kPoints && scenario.sensor.type == T::kPoints && scenario.sensor.rate_hz == 0.0) {
    scenario.sensor.rate_hz = kCameraRateHz;
  }
  scenario.sensor.type = type;
}

void applyDuration(recordings::Scenario& scenario, const std::optional<double>& duration_s) {
  if (!duration_s) return;
  if (!(std::isfinite(*duration_s) && *duration_s > 0 && *duration_s <= recordings::kMaxDuration_s)) {
    std::ostringstream v;
    v << *duration_s;
    throw ConfigError(
        "(command line)", "--duration", v.str(),
        "must be in (0, " + std::to_string(static_cast<long>(recordings::kMaxDuration_s)) + "] seconds");
  }
  scenario.duration_s = *duration_s;
}

std::vector<std::string> mappingFiles(const std::vector<std::string>& user) {
  std::vector<std::string> files;
  if (const std::string db = trainer::defaultMappingDb(); !db.empty()) files.push_back(db);
  files.insert(files.end(), user.begin(), user.end());
  return files;
}

std::string fmt(const std::optional<double>& v, const char* unit) {
  if (!v) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << *v << " " << unit;
  return s.str();
}

namespace {

// Rounded to two decimals without a sign on zero ("-0.00" reads as a measurement).
double unsignedZero(double v) {
  return std::abs(v) < 0.005 ? 0.0 : v;
}

// What the first impact hit, in words: "obstacle 1" or "the ground".
std::string impactTarget(const recordings::Event& e) {
  if (e.impact)
    return e.impact->obstacle_id ? "obstacle " + std::to_string(*e.impact->obstacle_id) : "the ground";
  return e.type == recordings::events::kGroundContact ? "the ground" : "an obstacle";
}

// The outcome line: one word, then one sentence a non-engineer reads (docs/metrics.md).
std::string outcomeLine(const recordings::Session& s) {
  const auto& m = s.summary;
  const recordings::Event* first = nullptr;
  for (const auto& e : s.events) {
    if (e.type == recordings::events::kCollision || e.type == recordings::events::kGroundContact) {
      first = &e;
      break;
    }
  }
  char buf[256];
  if (!first) {
    // Trapped is not safe flying: a session that stalled where its approach slowed says so (docs/metrics.md).
    if (const auto stuck = trainer::stuckFor(m)) {
      std::snprintf(buf, sizeof buf,
                    "STUCK: no contact, but no progress for the last %.1f s (it stalled at t = %.2f s, x = "
                    "%.2f m, and ended within %.1f m of there)",
                    *stuck, m.stop->t_s, m.stop->p_WB.x(), trainer::kStuckRadius_m);
      return buf;
    }
    std::snprintf(buf, sizeof buf, "%s: no contact with an obstacle or the ground", m.outcome.c_str());
    return buf;
  }
  const int impacts = m.collisions + m.ground_contacts;
  std::string speed = "speed not recorded";
  if (first->impact) {
    std::snprintf(buf, sizeof buf, "at %.2f m/s", first->impact->speed_mps);
    speed = buf;
  }
  std::snprintf(buf, sizeof buf, "%s: hit %s %s at t = %.2f s", m.outcome.c_str(),
                impactTarget(*first).c_str(), speed.c_str(), first->t_s);
  std::string out = buf;
  if (impacts > 1) {
    std::snprintf(buf, sizeof buf, " (%d impacts, fastest %s)", impacts,
                  m.max_impact_speed_mps ? fmt(m.max_impact_speed_mps, "m/s").c_str() : "not recorded");
    out += buf;
  }
  if (m.status == "crashed") out += "; the session ended there (--end-on-collision)";
  if (m.in_contact_at_end) out += "; still in contact at the end";
  return out;
}

}  // namespace

void printSummary(const recordings::Session& s, const std::string& record,
                  std::optional<std::size_t> n_frames) {
  const auto& m = s.summary;
  std::printf("outcome      %s\n", outcomeLine(s).c_str());
  std::printf("session      %s (%s, seed %llu, %.1f s simulated, %zu frames)\n", s.scenario.name.c_str(),
              s.summary.status.c_str(), static_cast<unsigned long long>(s.scenario.seed), m.duration_s,
              n_frames.value_or(s.frames.size()));
  std::printf("assist       %s\n", s.scenario.assist ? "on" : "off");
  std::printf("closest      %s vehicle hull to obstacle surface, %s vehicle centre to nearest sensed point\n",
              fmt(m.min_clearance_m, "m").c_str(), fmt(m.min_closest_point_m, "m").c_str());
  if (m.stop) {
    // Against a surface the slowest point is where the obstacle stopped the vehicle, not a stop.
    const char* label =
        m.stop->in_contact ? "impact      " : (m.stop->stopped ? "stopped     " : "slowest     ");
    std::printf(
        "%s at t = %.2f s, x = %.3f m, forward speed %.3f m/s: %.3f m vehicle hull to obstacle surface, "
        "%.3f m vehicle centre to nearest sensed point%s\n",
        label, m.stop->t_s, m.stop->p_WB.x(), m.stop->speed_mps, m.stop->clearance_m, m.stop->closest_point_m,
        !m.stop->in_contact ? ""
        // What it was against: the ground when it is on it (or never touched an obstacle), else the obstacle.
        : (m.collisions == 0 || m.stop->p_WB.z() < s.scenario.vehicle.arm_radius_m + 0.15)
            ? " (in contact: on the ground)"
            : " (in contact: stopped by the obstacle)");
  } else {
    std::printf("stopped      no point entered the sphere of influence\n");
  }
  // The head-on words only where there is an obstacle to climb over or pass (a city's buildings, gates and
  // an empty hover box have none), and never "climbed over: no" beside "passed: yes".
  if (!s.scenario.obstacles.empty()) {
    if (m.passed_obstacles && m.climbed_over) {
      std::printf("climbed over yes (max altitude %.2f m), passed the obstacle: yes\n", m.max_altitude_m);
    } else if (m.passed_obstacles) {
      std::printf("passed       the obstacle, around it rather than over it (max altitude %.2f m)\n",
                  m.max_altitude_m);
    } else {
      std::printf(
          "passed       not the obstacle: the flight ended short of its far side (max altitude %.2f m)\n",
          m.max_altitude_m);
    }
  }
  std::printf("collisions   %d with obstacles, %d ground contacts\n", m.collisions, m.ground_contacts);
  std::printf("final        (%.2f, %.2f, %.2f) m (world ENU: x east, y north, z up)\n",
              unsignedZero(m.final_position_W.x()), unsignedZero(m.final_position_W.y()),
              unsignedZero(m.final_position_W.z()));
  if (!record.empty()) std::printf("recorded     %s (%zu events)\n", record.c_str(), s.events.size());
}

}  // namespace pav::cli

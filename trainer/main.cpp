// pavtrainer: the command-line front end. Exit status: 0 ok, 2 bad input
// (a message names the file, field and value), 1 anything else.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "input/joystick.hpp"
#include "recordings/analysis.hpp"
#include "recordings/atomic_file.hpp"
#include "recordings/config_error.hpp"
#include "recordings/field_case.hpp"
#include "recordings/scenario.hpp"
#include "recordings/metrics.hpp"
#include "recordings/session.hpp"
#include "recordings/session_io.hpp"
#include "trainer/assets.hpp"
#include "trainer/camera_sensor.hpp"
#include "trainer/experiment.hpp"
#include "trainer/heatmap.hpp"
#include "trainer/pacer.hpp"
#include "trainer/pilots.hpp"
#include "trainer/replay.hpp"
#include "trainer/sensor.hpp"
#include "trainer/session_loop.hpp"
#include "trainer/world.hpp"
#include "trainer/version.hpp"

namespace {

using pav::recordings::ConfigError;

std::string utcNow() {
  // The creation time is metadata about the file, outside the simulation.
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Fails before any work if an output cannot be written, so a long run never ends in a lost result.
void checkOutputPath(const std::string& option, const std::string& path) {
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    throw ConfigError(path, option, path, "its folder " + dir.string() + " does not exist");
  }
  if (std::filesystem::is_directory(path)) throw ConfigError(path, option, path, "is a folder, not a file");
}

std::string fmt(const std::optional<double>& v, const char* unit) {
  if (!v) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << *v << " " << unit;
  return s.str();
}

void printSummary(const pav::recordings::Session& s, const std::string& record) {
  const auto& m = s.summary;
  std::printf("session      %s (%s, seed %llu, %.1f s simulated, %zu frames)\n", s.scenario.name.c_str(),
              s.summary.status.c_str(), static_cast<unsigned long long>(s.scenario.seed), m.duration_s,
              s.frames.size());
  std::printf("assist       %s\n", s.scenario.assist ? "on" : "off");
  std::printf("closest      %s to the obstacle surface (hull), %s to the nearest cloud point (centre)\n",
              fmt(m.min_clearance_m, "m").c_str(), fmt(m.min_closest_point_m, "m").c_str());
  if (m.stop) {
    std::printf("%s at t = %.2f s, x = %.3f m, forward speed %.3f m/s: %.3f m from the obstacle surface (hull), "
                "%.3f m to the nearest point\n",
                m.stop->stopped ? "stopped     " : "slowest     ", m.stop->t_s, m.stop->p_WB.x(), m.stop->speed_mps,
                m.stop->clearance_m, m.stop->closest_point_m);
  } else {
    std::printf("stopped      no point entered the SOI\n");
  }
  std::printf("climbed over %s (max altitude %.2f m), passed the obstacle: %s\n", m.climbed_over ? "yes" : "no",
              m.max_altitude_m, m.passed_obstacles ? "yes" : "no");
  std::printf("collisions   %d with obstacles, %d ground contacts\n", m.collisions, m.ground_contacts);
  std::printf("final        (%.2f, %.2f, %.2f) m\n", m.final_position_W.x(), m.final_position_W.y(),
              m.final_position_W.z());
  if (!record.empty()) std::printf("recorded     %s (%zu events)\n", record.c_str(), s.events.size());
}

void applySensor(pav::recordings::Scenario& scenario, const std::string& sensor) {
  using T = pav::recordings::SensorSpec::Type;
  if (sensor.empty()) return;
  if (sensor == "points") scenario.sensor.type = T::kPoints;
  else if (sensor == "stereo") scenario.sensor.type = T::kStereo;
  else if (sensor == "depth") scenario.sensor.type = T::kDepth;
  else throw ConfigError("(command line)", "--sensor", sensor, "must be stereo, depth or points");
}

struct FlyOptions {
  std::string scenario, record, participant, condition, sensor;  // sensor: empty keeps the scenario's
  std::optional<double> duration, pace;
  std::optional<std::uint64_t> seed;
  bool no_assist = false;
  // Who flies (--pilot and friends).
  std::string pilot = "cruise";
  std::string stick_config;
  std::vector<std::string> mappings;  // after the default database
  bool realtime = false;              // pace a scripted session at wall-clock speed too
};

// The mapping database shipped with the data (installed or in the source tree), then the user's files (later
// lines override earlier ones).
std::vector<std::string> mappingFiles(const std::vector<std::string>& user) {
  std::vector<std::string> files;
  if (const std::string db = pav::trainer::defaultMappingDb(); !db.empty()) files.push_back(db);
  files.insert(files.end(), user.begin(), user.end());
  return files;
}

int devices(const std::vector<std::string>& mappings) {
  const auto list = pav::input::listDevices(mappingFiles(mappings));
  if (list.empty()) std::printf("no joystick or gamepad connected\n");
  for (const auto& d : list) {
    std::printf("%d  %s  guid %s  %s  (%d axes, %d buttons, %d hats)\n", d.index, d.name.c_str(), d.guid.c_str(),
                d.game_controller ? "gamepad (mapped)" : "joystick (raw axes, no mapping)", d.axes, d.buttons,
                d.hats);
  }
  return 0;
}

// SIGINT / SIGTERM end the session cleanly: the loop polls this flag.
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) { g_signal = sig; }

void stamp(pav::recordings::Session& s, const FlyOptions& o, const std::string& created) {
  s.software_version = pav::trainer::kVersion;
  s.software_commit = pav::trainer::kCommit;
  s.created_utc = created;
  s.scenario_path = o.scenario;
  s.participant = o.participant;
  s.condition = o.condition;
}

int fly(FlyOptions o) {
  if (!o.record.empty()) checkOutputPath("--record", o.record);
  o.scenario = pav::trainer::resolveDataFile("--scenario", o.scenario, "scenarios");  // a path, or a built-in name
  auto scenario = pav::recordings::loadScenario(o.scenario);
  applySensor(scenario, o.sensor);
  if (o.duration) {
    if (!(std::isfinite(*o.duration) && *o.duration > 0)) {
      throw ConfigError("(command line)", "--duration", std::to_string(*o.duration), "must be > 0 seconds");
    }
    scenario.duration_s = *o.duration;
  }
  if (o.pace && !(std::isfinite(*o.pace) && *o.pace > 0)) {
    throw ConfigError("(command line)", "--pace", std::to_string(*o.pace), "must be > 0 (1 = real time)");
  }
  if (o.no_assist) scenario.assist = false;
  if (o.seed) scenario.seed = *o.seed;
  const auto choice = pav::trainer::parsePilotChoice(o.pilot);
  pav::input::SdlEventPump sdl_events;  // before the pilot: it outlives its subscribers
  const auto pilot_ptr = pav::trainer::makePilot(choice, scenario,
                                                 {mappingFiles(o.mappings), o.stick_config, o.participant}, sdl_events);
  pav::input::Pilot& pilot = *pilot_ptr;
  const auto world = pav::trainer::buildWorld(scenario);
  const auto sensor = pav::trainer::makeSensor(scenario, world);
  const std::string created = utcNow();

  std::optional<pav::recordings::Journal> journal;
  if (!o.record.empty()) {
    auto header = pav::trainer::sessionHeader(scenario, pilot, *sensor);
    stamp(header, o, created);
    journal.emplace(o.record + ".journal", header);
  }
  pav::trainer::LoopOptions loop;
  if (journal) {
    loop.on_frame = [&](const pav::recordings::Frame& f) { journal->frame(f); };
    loop.on_event = [&](const pav::recordings::Event& e) { journal->event(e); };
  }
  g_signal = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  loop.should_stop = [] { return g_signal != 0; };
  loop.before_control = [&] { sdl_events.pump(); };  // pads (hot-plug, axes); nothing without SDL subscribers
  // A person at the stick flies in real time; --pace / --realtime pace any pilot. The wall clock only decides
  // when the next tick may run, never what it computes.
  const bool interactive = choice.kind == pav::trainer::PilotChoice::Kind::kJoystick;
  pav::trainer::RealTimePacer pacer(o.pace.value_or(1.0));
  if (interactive || o.realtime || o.pace) loop.pace = [&](double t) { pacer(t); };
  auto session = pav::trainer::runSession(scenario, world, pilot, *sensor, loop);
  if (pacer.overruns() > 0) {
    std::fprintf(stderr, "pavtrainer: fell behind real time %lld times (worst %.3f s)\n",
                 static_cast<long long>(pacer.overruns()), pacer.maxLag_s());
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  stamp(session, o, created);
  if (!o.record.empty()) {
    pav::recordings::writeSession(session, o.record);
    journal->finishAndRemove();  // the complete session supersedes the journal
  }
  printSummary(session, o.record);
  return g_signal ? 128 + g_signal : 0;
}

int replay(const std::string& path, const std::vector<std::string>& sets, const std::string& record) {
  if (!record.empty()) checkOutputPath("--record", record);
  if (!sets.empty() && record.empty()) {
    throw ConfigError("(command line)", "--record", "", "is required with --set: the what-if flight is a new session");
  }
  const auto recorded = pav::recordings::readSession(path);
  auto result = pav::trainer::replaySession(recorded, sets);
  result.session.software_version = pav::trainer::kVersion;
  result.session.software_commit = pav::trainer::kCommit;
  result.session.created_utc = utcNow();
  result.session.scenario_path = recorded.scenario_path;
  result.session.replay_of = path;
  if (!record.empty()) pav::recordings::writeSession(result.session, record);
  if (!sets.empty()) {
    std::printf("what-if: %s re-flown with", path.c_str());
    for (const auto& s : sets) std::printf(" %s", s.c_str());
    std::printf(" (the recorded pilot inputs, open loop)\n");
    printSummary(result.session, record);
    return 0;
  }
  if (result.first_divergence) {
    std::printf("replay DIVERGES after %zu identical frames: first difference at %s\n", result.frames_compared,
                result.divergence.c_str());
    return 1;
  }
  std::printf("replay identical: %zu of %zu frames bit for bit\n", result.frames_compared, recorded.frames.size());
  if (!record.empty()) std::printf("recorded     %s\n", record.c_str());
  return 0;
}

int recover(const std::string& journal, std::string output) {
  if (output.empty()) {
    const std::string suffix = ".journal";
    output = journal.size() > suffix.size() && journal.ends_with(suffix) ? journal.substr(0, journal.size() - suffix.size())
                                                                        : journal + ".recovered.json";
  }
  checkOutputPath("--output", output);
  if (std::filesystem::exists(output)) {
    throw ConfigError(output, "--output", output, "exists already; nothing was overwritten (give another --output)");
  }
  const auto rec = pav::recordings::recoverJournal(journal);
  pav::recordings::writeSession(rec.session, output);
  std::printf("recovered    %zu frames and %zu events from %s (%zu lines) -> %s, status aborted\n",
              rec.session.frames.size(), rec.session.events.size(), journal.c_str(), rec.lines, output.c_str());
  if (rec.torn_last_line) std::printf("torn line    %s\n", rec.torn_detail.c_str());
  return 0;
}

int analyze(const std::vector<std::string>& paths, const std::string& csv, const std::string& json,
            double clearance_m) {
  if (!csv.empty()) checkOutputPath("--csv", csv);
  if (!json.empty()) checkOutputPath("--json", json);
  if (!(std::isfinite(clearance_m) && clearance_m > 0)) {
    throw ConfigError("(command line)", "--clearance", std::to_string(clearance_m), "must be > 0 m");
  }
  pav::recordings::MetricsOptions options;
  options.clearance_threshold_m = clearance_m;
  std::vector<pav::recordings::AnalyzedSession> sessions;
  for (const auto& p : paths) {
    const auto s = pav::recordings::readSession(p);
    sessions.push_back({p, s.participant, s.condition, s.summary.status,
                        pav::recordings::computeMetrics(s.scenario, s.frames, s.events, options)});
  }
  const auto stats = pav::recordings::byCondition(sessions);
  std::fputs(pav::recordings::analysisTable(sessions, stats).c_str(), stdout);
  if (!csv.empty()) pav::recordings::writeFileAtomically(csv, pav::recordings::analysisCsv(sessions, stats));
  if (!json.empty()) pav::recordings::writeFileAtomically(json, pav::recordings::analysisJson(sessions, stats));
  return 0;
}

int exportCsv(const std::string& path, const std::string& csv) {
  checkOutputPath("--csv", csv);
  const auto s = pav::recordings::readSession(path);
  pav::recordings::writeFileAtomically(csv, pav::recordings::framesCsv(s));
  std::printf("exported     %zu frames of %s -> %s\n", s.frames.size(), path.c_str(), csv.c_str());
  return 0;
}

// The paper's Section VI: a stationary sensor, a moving figure; forces and inputs over time, in the session
// and as a plot.
int experiment(const std::string& scenario_arg, const std::string& record, const std::string& plot,
               std::optional<double> duration, const std::string& sensor) {
  if (!record.empty()) checkOutputPath("--record", record);
  if (!plot.empty()) checkOutputPath("--plot", plot);
  const std::string scenario_path = pav::trainer::resolveDataFile("--scenario", scenario_arg, "scenarios");
  auto scenario = pav::recordings::loadScenario(scenario_path);
  applySensor(scenario, sensor);
  if (duration) {
    if (!(std::isfinite(*duration) && *duration > 0)) {
      throw ConfigError("(command line)", "--duration", std::to_string(*duration), "must be > 0 seconds");
    }
    scenario.duration_s = *duration;
  }
  const auto world = pav::trainer::buildWorld(scenario);
  const auto sensor_ptr = pav::trainer::makeSensor(scenario, world);
  auto session = pav::trainer::runExperiment(scenario, world, *sensor_ptr, scenario.sensor.rig.R_BC());
  session.software_version = pav::trainer::kVersion;
  session.software_commit = pav::trainer::kCommit;
  session.created_utc = utcNow();
  session.scenario_path = scenario_path;
  if (!record.empty()) pav::recordings::writeSession(session, record);
  if (!plot.empty()) pav::trainer::writeExperimentPlot(session, plot);
  const auto st = pav::trainer::experimentStats(session);
  std::printf("experiment   %s (%s sensor, %.1f s, %zu frames, %zu with points in the SOI)\n", scenario.name.c_str(),
              session.sensor.c_str(), session.summary.duration_s, st.frames, st.frames_in_soi);
  std::printf("nearest      %s to the nearest cloud point\n", fmt(session.summary.min_closest_point_m, "m").c_str());
  std::printf("optical axis %10s %10s %10s %10s %10s %10s %9s\n", "F min", "F max", "F mean", "u min", "u max",
              "u mean", "dominant");
  const char* names[3] = {"x (roll)", "y (-thrust)", "z (pitch)"};
  for (int k = 0; k < 3; ++k) {
    const auto& a = st.axis[k];
    std::printf("%-12s %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %8.0f%%\n", names[k], a.f_min, a.f_max, a.f_mean,
                a.u_min, a.u_max, a.u_mean, 100.0 * a.dominant_share);
  }
  if (!record.empty()) std::printf("recorded     %s (%zu events)\n", record.c_str(), session.events.size());
  if (!plot.empty()) std::printf("plot         %s\n", plot.c_str());
  return 0;
}

struct GridOptions {
  std::string plane = "xy";
  double extent_m = 0.0;  // 0: 1.2 (r_soi + r_m)
  int cells = 301;
  std::optional<double> approach_speed;
  std::string csv, png;
};

// The potential of one obstacle point placed at each cell of a body-frame plane through the vehicle.
int fieldGrid(const pav::recordings::FieldCase& c, const GridOptions& g) {
  if (g.cells < 3 || g.cells > 4001) {
    throw ConfigError("(command line)", "--cells", std::to_string(g.cells), "must be in [3, 4001]");
  }
  if (g.plane != "xy" && g.plane != "xz") throw ConfigError("(command line)", "--grid", g.plane, "must be xy or xz");
  if (g.approach_speed && !(std::isfinite(*g.approach_speed) && *g.approach_speed >= 0)) {
    throw ConfigError("(command line)", "--approach-speed", std::to_string(*g.approach_speed), "must be >= 0 m/s");
  }
  if (g.csv.empty() && g.png.empty()) throw ConfigError("(command line)", "--csv/--png", "", "give at least one output");
  if (!g.csv.empty()) checkOutputPath("--csv", g.csv);
  if (!g.png.empty()) checkOutputPath("--png", g.png);
  const double speed = g.approach_speed.value_or(c.vehicle_velocity_B.norm());
  const double r_m = speed * speed / (2.0 * c.field.a_max_mps2);
  const double extent = g.extent_m > 0 ? g.extent_m : 1.2 * (c.field.r_soi_m + r_m);
  const int n = g.cells;
  std::vector<double> values(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  std::ostringstream csv;
  csv.precision(17);
  csv << (g.plane == "xy" ? "x,y,potential\n" : "x,z,potential\n");
  double vmax = 0.0;
  std::vector<double> finite;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double a = -extent + 2.0 * extent * col / (n - 1);
      const double b = extent - 2.0 * extent * row / (n - 1);  // row 0 at the top
      const Eigen::Vector3d p = g.plane == "xy" ? Eigen::Vector3d(a, b, 0) : Eigen::Vector3d(a, 0, b);
      // --approach-speed: the vehicle heads straight at the point from every cell, so r_m is uniform (Fig. 2).
      const Eigen::Vector3d v =
          g.approach_speed ? Eigen::Vector3d(p.norm() > 0 ? Eigen::Vector3d(speed * p.normalized()) : Eigen::Vector3d::Zero())
                           : c.vehicle_velocity_B;
      const double u = pav::avoidance::pointField(c.field, p, v).potential;
      values[static_cast<std::size_t>(row * n + col)] = u;
      if (std::isfinite(u) && u > 0) finite.push_back(u);
      csv << a << "," << b << ",";
      if (std::isinf(u)) {
        csv << "inf\n";  // inside the braking distance: eq 3's infinite branch
      } else {
        csv << u << "\n";
      }
    }
  }
  if (!finite.empty()) {
    std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(finite.size() * 99 / 100),
                     finite.end());
    vmax = finite[finite.size() * 99 / 100];
  }
  if (!g.csv.empty()) pav::recordings::writeFileAtomically(g.csv, csv.str());
  if (!g.png.empty()) pav::trainer::writeHeatmapPng(g.png, values, n, n, vmax);
  std::printf("grid %s, %d x %d cells over +-%.2f m, r_m %.3f m, colour scale to %.4g (99th percentile)\n",
              g.plane.c_str(), n, n, extent, r_m, vmax);
  return 0;
}

int field(const std::string& input, const std::string& output, bool grid, const GridOptions& g) {
  if (!output.empty()) checkOutputPath("--output", output);
  const auto c = pav::recordings::loadFieldCase(input);
  if (grid) return fieldGrid(c, g);
  pav::recordings::FieldResult res;
  for (std::size_t i = 0; i < c.points_B.size(); ++i) {
    const Eigen::Vector3d v_WP = c.point_velocities_B.empty() ? Eigen::Vector3d::Zero() : c.point_velocities_B[i];
    res.points.push_back(pav::avoidance::pointField(c.field, c.points_B[i], c.vehicle_velocity_B, v_WP));
  }
  res.cloud = pav::avoidance::aggregate(res.points);
  res.correction = pav::avoidance::convert(c.converter, res.cloud.force_total_B);
  const std::string text = pav::recordings::fieldResultJson(res);
  if (output.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
  } else {
    pav::recordings::writeFileAtomically(output, text);
    std::printf("n_in_soi %zu, force_total (%.6g, %.6g, %.6g), control [roll %.6g, pitch %.6g, thrust %.6g] -> %s\n",
                res.cloud.n_in_set, res.cloud.force_total_B.x(), res.cloud.force_total_B.y(),
                res.cloud.force_total_B.z(), res.correction.roll, res.correction.pitch, res.correction.thrust,
                output.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PAV Trainer: operator-in-the-loop flight trainer with dynamic potential field collision avoidance"};
  app.set_version_flag("--version", std::string(pav::trainer::kVersion) + " (" + pav::trainer::kCommit + ")");
  app.require_subcommand(1);

  FlyOptions fo;
  auto* fly_cmd = app.add_subcommand("fly", "fly a scenario headless: scripted pilot, gamepad, pilot script or replay");
  fly_cmd->add_option("--scenario", fo.scenario, "scenario JSON, or a built-in name (paper-headon, ...)")->required();
  fly_cmd->add_option("--record", fo.record, "write the session JSON here (journal beside it while flying)");
  fly_cmd->add_option("--duration", fo.duration, "simulated seconds (overrides the scenario)");
  fly_cmd->add_option("--seed", fo.seed, "seed for the world's random points (overrides the scenario)");
  fly_cmd->add_option("--sensor", fo.sensor, "stereo | depth | points (overrides the scenario's sensor.type)");
  fly_cmd->add_option("--participant", fo.participant,
                      "participant id for the session header; operator scripts: the simulated participant");
  fly_cmd->add_option("--condition", fo.condition, "condition label (analyze groups by it)");
  fly_cmd->add_option("--pace", fo.pace, "run at this multiple of real time (1 = live); default: as fast as possible");
  fly_cmd->add_flag("--no-assist", fo.no_assist, "fly without the avoidance correction");
  fly_cmd->add_option("--pilot", fo.pilot, "cruise (default) | joystick[:INDEX] | script:FILE|NAME | replay:SESSION");
  fly_cmd->add_option("--stick", fo.stick_config, "stick configuration JSON (axes, deadzone, expo, ...)");
  fly_cmd->add_option("--mappings", fo.mappings, "extra SDL mapping file(s), GUID,name,mapping lines");
  fly_cmd->add_flag("--realtime", fo.realtime, "pace a scripted pilot at wall-clock speed too (= --pace 1)");

  std::vector<std::string> device_mappings;
  auto* devices_cmd = app.add_subcommand("devices", "list the joysticks and gamepads connected");
  devices_cmd->add_option("--mappings", device_mappings, "extra SDL mapping file(s)");

  std::string session_path, replay_record;
  std::vector<std::string> sets;
  auto* replay_cmd = app.add_subcommand("replay", "re-fly a session from its header and pilot inputs; check it is identical");
  replay_cmd->add_option("session", session_path, "session JSON")->required();
  replay_cmd->add_option("--set", sets, "what-if: change a scenario parameter, e.g. field.mu=30 (repeatable)");
  replay_cmd->add_option("--record", replay_record, "write the re-flown session here");

  std::string journal_path, recover_out;
  auto* recover_cmd = app.add_subcommand("recover", "rebuild a session from the journal a crash left behind");
  recover_cmd->add_option("journal", journal_path, "OUT.json.journal")->required();
  recover_cmd->add_option("--output", recover_out, "session to write (default: the journal's name without .journal)");

  std::vector<std::string> analyze_paths;
  std::string analyze_csv, analyze_json;
  double clearance_m = 1.0;
  auto* analyze_cmd = app.add_subcommand("analyze", "human-factors metrics per session and per condition");
  analyze_cmd->add_option("sessions", analyze_paths, "session JSON files")->required();
  analyze_cmd->add_option("--csv", analyze_csv, "write the table as CSV");
  analyze_cmd->add_option("--json", analyze_json, "write the table as JSON");
  analyze_cmd->add_option("--clearance", clearance_m, "threshold of 'time below clearance' [m] (default 1)");

  std::string export_path, export_csv;
  auto* export_cmd = app.add_subcommand("export", "frames of a session as a wide CSV");
  export_cmd->add_option("session", export_path, "session JSON")->required();
  export_cmd->add_option("--csv", export_csv, "CSV to write")->required();

  std::string plot, exp_scenario, exp_record, exp_sensor;
  std::optional<double> exp_duration;
  auto* exp_cmd = app.add_subcommand("experiment", "the paper's stationary-sensor experiments: forces and inputs");
  exp_cmd->add_option("--scenario", exp_scenario, "scenario JSON, or a built-in name (experiment-up-down, ...)")
      ->required();
  exp_cmd->add_option("--record", exp_record, "write the session JSON here (atomically)");
  exp_cmd->add_option("--plot", plot, "forces and control inputs over time as a PNG");
  exp_cmd->add_option("--duration", exp_duration, "simulated seconds (overrides the scenario)");
  exp_cmd->add_option("--sensor", exp_sensor, "stereo | depth | points (overrides the scenario's sensor.type)");

  std::string input, output;
  bool grid_flag = false;
  GridOptions grid;
  auto* field_cmd = app.add_subcommand("field", "evaluate the potential field on a case, or over a grid");
  field_cmd->add_option("--input", input, "case JSON: params, vehicle_velocity, points, point_velocities")->required();
  field_cmd->add_option("--output", output, "result JSON (default: standard output)");
  field_cmd->add_option("--grid", grid.plane, "grid mode: the body plane xy or xz")->each([&](const std::string&) {
    grid_flag = true;
  });
  field_cmd->add_option("--extent", grid.extent_m, "grid half-width [m] (default 1.2 (r_soi + r_m))");
  field_cmd->add_option("--cells", grid.cells, "cells per side");
  field_cmd->add_option("--approach-speed", grid.approach_speed,
                        "vehicle heads at the point at this speed from every cell (uniform r_m, Fig. 2)");
  field_cmd->add_option("--csv", grid.csv, "grid as CSV");
  field_cmd->add_option("--png", grid.png, "grid as a PNG heat map");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*fly_cmd) return fly(fo);
    if (*devices_cmd) return devices(device_mappings);
    if (*replay_cmd) return replay(session_path, sets, replay_record);
    if (*recover_cmd) return recover(journal_path, recover_out);
    if (*analyze_cmd) return analyze(analyze_paths, analyze_csv, analyze_json, clearance_m);
    if (*export_cmd) return exportCsv(export_path, export_csv);
    if (*exp_cmd) return experiment(exp_scenario, exp_record, plot, exp_duration, exp_sensor);
    if (*field_cmd) return field(input, output, grid_flag, grid);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "pavtrainer: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "pavtrainer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pavtrainer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

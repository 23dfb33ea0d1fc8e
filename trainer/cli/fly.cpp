// pavtrainer fly, devices: fly a scenario with a scripted pilot, a gamepad, a pilot script or a replay.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <memory>
#include <tuple>

#include "haptics/sdl_sinks.hpp"
#include "haptics/udp_sink.hpp"
#include "input/joystick.hpp"
#include "input/keyboard_pilot.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/render/flight_plot.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/haptics.hpp"
#include "trainer/session/lesson.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/video.hpp"

namespace pav::cli {
namespace {

std::uint64_t parseSeed(const std::string& text, const char* option = "--seed") {
  std::uint64_t v = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text[0] == '-' || text[0] == '+' || ec != std::errc() || p != end) {
    throw recordings::ConfigError("(command line)", option, text.substr(0, 40),
                                  "must be an integer in [0, 18446744073709551615]");
  }
  return v;
}

struct FlyOptions {
  std::string scenario, record, participant, condition, sensor;  // sensor: empty keeps the scenario's
  std::string plot;  // forces, control inputs and position over time as a PNG (Figs 7-9)
  std::optional<double> duration, pace;
  std::string seed;  // text: CLI11 clamps "-1" to 2^64-1, so it is parsed strictly here
  bool no_assist = false;
  bool overwrite = false;  // replace an existing --record session (and discard its left journal)
  std::string pilot;       // empty: cruise, or the lesson's pilot
  std::string lesson;      // --lesson NAME|FILE (docs/lessons.md)
  std::string stick_config;
  std::vector<std::string> mappings;  // after the default database
  bool realtime = false;              // pace a scripted session at wall-clock speed too
  bool end_on_collision = false;      // the first impact ends the session (status crashed)
  std::vector<std::string> sets;      // closed-loop what-ifs: key=value on the scenario before flying
  std::string participant_seed;       // the simulated participants' seed source; default: the scenario's seed
  std::string haptics;                // --haptics LAW: overrides the scenario's haptics.law
  std::string haptics_udp;            // --haptics-udp HOST:PORT: the cue as a UDP stream
  std::optional<int> haptics_rumble;  // --haptics-rumble INDEX: a gamepad's rumble motors
  std::optional<int> haptics_ff;      // --haptics-ff INDEX: an SDL_Haptic force-feedback stick
  bool batch_cell =
      false;          // runFlyCommandLine: no progress bar; a signal kills the cell (its journal is re-flown)
  std::string study;  // --study NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH: a batch cell's header stamp
  bool view = false;  // --view: the live window
  std::string view_size = "960x540";
  std::string screenshot_at;  // T:FILE.png
  std::string video;          // --video FILE.mp4
  double video_fps = 30.0;
  std::string video_size = "1280x720";
  std::string video_view = "chase";
  std::string flight_mode;             // --flight-mode: the keyboard's or a pad's assisted mode
  std::optional<double> results_wait;  // --results-wait S: the results screen's wait (default: for a key)
  std::string results_screenshot;      // --results-screenshot FILE.png
  int attempt = 1;                     // the results screen's retry: the attempt's number
};

/// Exit status of a flight whose lesson was failed (docs/lessons.md): the session is recorded as usual.
constexpr int kExitLessonFailed = 3;

// --study as the header's study stamp (docs/studies.md).
recordings::StudyStamp parseStudy(const std::string& text) {
  recordings::StudyStamp st;
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t c; (c = text.find(':', start)) != std::string::npos; start = c + 1)
    parts.push_back(text.substr(start, c - start));
  parts.push_back(text.substr(start));
  const auto hex16 = [](const std::string& h) {
    return h.size() == 16 && h.find_first_not_of("0123456789abcdef") == std::string::npos;
  };
  if ((parts.size() != 4 && parts.size() != 5) || parts[0].empty() || !hex16(parts[1]) || !hex16(parts[3])) {
    throw recordings::ConfigError(
        "(command line)", "--study", text,
        "must be NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH[:POSITION] (16 hex digits each hash)");
  }
  st.experiment = parts[0];
  st.experiment_hash = parts[1];
  st.cell = parseSeed(parts[2], "--study");
  st.config_hash = parts[3];
  if (parts.size() == 5) st.position = parseSeed(parts[4], "--study");  // the condition's place in the order
  return st;
}

// The lesson's live state as the HUD's task line: the task, gates k/n and a lost criterion; the clock counts
// down to the time limit (up when there is none).
trainer::HudTask hudTask(const recordings::LessonLive& l) {
  trainer::HudTask t;
  t.text = l.task;
  if (l.gates_total > 0)
    t.status = "passed " + std::to_string(l.gates_passed) + " of " + std::to_string(l.gates_total) + " gates";
  if (l.verdict != "flying") t.status += (t.status.empty() ? "" : "  ") + l.verdict;
  t.failing = l.verdict.rfind("failing", 0) == 0;
  t.time_label = l.time_limit_s > 0 ? "TIME LEFT" : "ELAPSED";
  t.time_s = l.time_limit_s > 0 ? std::max(0.0, l.time_limit_s - l.elapsed_s) : l.elapsed_s;
  return t;
}

// The record path of retry k: OUT.json -> OUT-retry2.json (every attempt is kept).
std::string retryPath(const std::string& record, int attempt) {
  if (record.empty() || attempt <= 1) return record;
  const auto dot = record.rfind(".json");
  const std::string tail = "-retry" + std::to_string(attempt);
  return dot == std::string::npos ? record + tail : record.substr(0, dot) + tail + record.substr(dot);
}

trainer::ViewMode parseViewMode(const std::string& text, const char* option) {
  if (text == "chase") return trainer::ViewMode::kChase;
  if (text == "first-person" || text == "fpv") return trainer::ViewMode::kFirstPerson;
  if (text == "top-down" || text == "top") return trainer::ViewMode::kTopDown;
  throw recordings::ConfigError("(command line)", option, text, "must be chase, first-person or top-down");
}

int fly(FlyOptions o, recordings::Summary* summary_out = nullptr,
        trainer::ResultsChoice* choice_out = nullptr) {
  using recordings::ConfigError;
  std::optional<LessonPlan> lesson;
  if (!o.lesson.empty()) {
    if (!o.scenario.empty())
      throw ConfigError("(command line)", "--scenario", o.scenario,
                        "is the lesson's own: give --lesson alone");
    if (o.duration)
      throw ConfigError("(command line)", "--duration", std::to_string(*o.duration),
                        "is the lesson's own (its time limit): give --lesson without --duration");
    lesson = planLesson(o.lesson);
    o.scenario = lesson->scenario;
    if (o.pilot.empty()) o.pilot = lesson->pilot;
  }
  if (o.scenario.empty())
    throw ConfigError("(command line)", "--scenario", "(missing)", "or --lesson is required");
  if (o.pilot.empty()) o.pilot = "cruise";
  o.scenario = trainer::resolveDataFile("--scenario", o.scenario, "scenarios");  // a path, or a built-in name
  const auto choice = trainer::parsePilotChoice(o.pilot);
  std::vector<std::pair<std::string, std::string>> inputs = {{"--scenario", o.scenario}};
  if (choice.kind == trainer::PilotChoice::Kind::kReplay) inputs.emplace_back("--pilot", choice.file);
  if (choice.kind == trainer::PilotChoice::Kind::kScript) {
    inputs.emplace_back("--pilot", trainer::resolveDataFile("--pilot script", choice.file, "pilots"));
  }
  if (!o.stick_config.empty())
    inputs.emplace_back("--stick", trainer::resolveDataFile("--stick", o.stick_config, "input"));
  for (const auto& m : o.mappings) inputs.emplace_back("--mappings", m);
  // The live view and the video: checked before anything is read or flown (no display: exit 2).
  if (choice.kind == trainer::PilotChoice::Kind::kKeyboard && !o.view) {
    throw ConfigError("(command line)", "--pilot", o.pilot,
                      "keyboard needs --view (its keys come from the window)");
  }
  if (!o.flight_mode.empty() && choice.kind != trainer::PilotChoice::Kind::kKeyboard &&
      choice.kind != trainer::PilotChoice::Kind::kJoystick)
    throw ConfigError("(command line)", "--flight-mode", o.flight_mode, "needs --pilot keyboard or joystick");
  if ((o.results_wait || !o.results_screenshot.empty()) && !o.view)
    throw ConfigError("(command line)", o.results_wait ? "--results-wait" : "--results-screenshot",
                      o.results_screenshot, "needs --view");
  if (!o.screenshot_at.empty() && !o.view)
    throw ConfigError("(command line)", "--screenshot-at", o.screenshot_at, "needs --view");
  std::optional<std::pair<double, std::string>> screenshot;
  if (!o.screenshot_at.empty()) screenshot = trainer::parseScreenshotAt(o.screenshot_at);
  std::optional<std::pair<int, int>> view_size;
  if (o.view) {
    view_size = trainer::parseVideoSize(o.view_size, "--view-size");
    if (!trainer::displayAvailable()) {
      throw ConfigError(
          "(command line)", "--view", "",
          "needs a display to open its window on: DISPLAY is not set (run it on the desktop, or "
          "under xvfb-run; headless runs need no --view)");
    }
  }
  std::optional<trainer::VideoOptions> video;
  if (!o.video.empty()) {
    trainer::VideoOptions v;
    v.path = o.video;
    v.fps = o.video_fps;
    std::tie(v.width, v.height) = trainer::parseVideoSize(o.video_size);
    v.mode = parseViewMode(o.video_view, "--video-view");
    v.progress = ::isatty(2) != 0;
    trainer::checkVideoOptions(v);
    video = v;
  }
  checkFiles(inputs,
             {{"--record", o.record, recordings::OutputKind::kSessionWithJournal},
              {"--plot", o.plot, recordings::OutputKind::kDerived},
              {"--screenshot-at", screenshot ? screenshot->second : "", recordings::OutputKind::kDerived},
              {"--video", o.video, recordings::OutputKind::kDerived}},
             o.overwrite);
  auto scenario = recordings::loadScenario(o.scenario);
  // The file, then --set, then the dedicated options (--sensor, --duration, --no-assist, --seed) on top.
  if (!o.sets.empty()) scenario = recordings::applyOverrides(scenario, o.sets);
  if (lesson) trainer::applyLesson(lesson->spec, scenario);  // its duration and forced assist
  if (!o.haptics.empty()) {
    haptics::Law law;
    if (!haptics::lawFromName(o.haptics, law))
      throw ConfigError("(command line)", "--haptics", o.haptics,
                        "must be force, stiffness, vibration, filter or off");
    scenario.haptics.law = law;
  }
  applySensor(scenario, o.sensor);
  applyDuration(scenario, o.duration);
  if (video) trainer::checkVideoFlight(*video, scenario.duration_s);
  if (screenshot && screenshot->first > scenario.duration_s)
    throw ConfigError("(command line)", "--screenshot-at", o.screenshot_at,
                      "T is past the end of the flight (" + std::to_string(scenario.duration_s) +
                          " s): it would never be taken");
  if (o.pace && !(std::isfinite(*o.pace) && *o.pace > 0)) {
    throw ConfigError("(command line)", "--pace", std::to_string(*o.pace), "must be > 0 (1 = real time)");
  }
  if (o.no_assist) scenario.assist = false;
  if (!o.seed.empty()) scenario.seed = parseSeed(o.seed);
  if (const std::string w = recordings::filterSpacingWarning(scenario); !w.empty())
    std::fprintf(stderr, "pavtrainer: warning: %s: %s\n", o.scenario.c_str(), w.c_str());
  // The labels agree with what is flown (haptics: none in a plain fly; a haptic component names its law).
  const bool haptics_on = scenario.haptics.law != haptics::Law::kOff;
  trainer::checkCondition(o.condition, scenario.assist,
                          haptics_on ? haptics::lawName(scenario.haptics.law) : "none");
  const std::uint64_t participant_seed =
      o.participant_seed.empty() ? scenario.seed : parseSeed(o.participant_seed, "--participant-seed");
  input::SdlEventPump sdl_events;  // before the pilot: it outlives its subscribers
  const trainer::PilotOptions pilot_options{mappingFiles(o.mappings), o.stick_config, o.participant,
                                            o.flight_mode};
  const auto pilot = trainer::makePilot(choice, scenario, pilot_options, sdl_events, participant_seed);
  trainer::PumpSdlEvents pump_sdl_events(sdl_events);  // nothing to do without SDL subscribers
  // Sinks open before anything is recorded: an unresolvable host or a bad port is exit 2 with nothing
  // written.
  if ((!o.haptics_udp.empty() || o.haptics_rumble || o.haptics_ff) && !haptics_on) {
    throw ConfigError(
        "(command line)",
        !o.haptics_udp.empty() ? "--haptics-udp"
        : o.haptics_rumble     ? "--haptics-rumble"
                               : "--haptics-ff",
        o.haptics_udp,
        "needs a haptic law (--haptics force|stiffness|vibration|filter, or the scenario's haptics.law)");
  }
  std::optional<haptics::UdpCueSink> udp;
  if (!o.haptics_udp.empty())
    udp.emplace(haptics::parseEndpoint(o.haptics_udp, "--haptics-udp"), scenario.haptics);
  std::optional<haptics::RumbleSink> rumble;
  if (o.haptics_rumble) rumble.emplace(sdl_events, *o.haptics_rumble);
  std::optional<haptics::ForceFeedbackSink> ff;
  if (o.haptics_ff) ff.emplace(sdl_events, *o.haptics_ff);
  std::vector<haptics::CueSink*> sinks;
  if (udp) sinks.push_back(&*udp);
  if (rumble) sinks.push_back(&*rumble);
  if (ff) sinks.push_back(&*ff);
  std::optional<trainer::HapticsCue> cue;

  trainer::RecordedRequest rq;
  rq.scenario = scenario;
  rq.pilot = pilot.get();
  rq.components.push_back(&pump_sdl_events);
  if (haptics_on)
    rq.components.push_back(&cue.emplace(scenario.haptics, scenario.control_hz, pilot.get(), sinks));
  std::optional<trainer::LessonCheck> lesson_check;
  if (lesson) rq.components.push_back(&lesson_check.emplace(lesson->spec, scenario));
  rq.lesson = lesson_check ? &*lesson_check : nullptr;
  // A headless run shows its progress on a terminal (nothing on a pipe or a file).
  trainer::ProgressBar progress_bar(2, scenario.duration_s);
  if (choice.kind != trainer::PilotChoice::Kind::kJoystick && !o.batch_cell)
    rq.components.push_back(&progress_bar);
  // A batch cell stopped by a signal (preemption, scancel) must not leave a complete "aborted" session that a
  // resumed study would take as done: without handlers it dies, and its journal makes the cell fly again.
  rq.handle_signals = !o.batch_cell;
  rq.record_path = o.record;
  rq.overwrite = o.overwrite;
  // Only the plot and the window's replay need them in memory; the session streams to disk.
  rq.keep_frames = !o.plot.empty() || o.view;
  rq.end_on_collision = o.end_on_collision;
  rq.stamp = {o.scenario, o.participant, o.condition, {}, o.sets, std::nullopt};
  if (!o.study.empty()) rq.stamp.study = parseStudy(o.study);
  recordings::Session provenance;
  trainer::recordPilotProvenance(choice, pilot_options, participant_seed, provenance);
  if (provenance.participant_model) rq.stamp.participant = provenance.participant_model->id;
  rq.pilot_script_path = provenance.pilot_script_path;
  rq.pilot_script_json = provenance.pilot_script_json;
  rq.participant_model = provenance.participant_model;
  // A scripted or live pilot flies the changed scenario and reacts to it; a replayed stick cannot.
  if (!o.sets.empty())
    rq.what_if = choice.kind == trainer::PilotChoice::Kind::kReplay ? "open_loop" : "closed_loop";
  // The window and the video draw the compiled world: made once runRecorded has built it.
  std::optional<trainer::LiveView> live;
  std::optional<trainer::VideoRecorder> recorder;
  trainer::HapticsCue* cue_ptr = cue ? &*cue : nullptr;
  rq.world_components = [&](const recordings::Scenario& sc, const trainer::World& world) {
    std::vector<trainer::SessionComponent*> out;
    if (o.view) {
      trainer::LiveViewOptions lo;
      std::tie(lo.width, lo.height) = *view_size;
      if (screenshot) {
        lo.screenshot_t_s = screenshot->first;
        lo.screenshot_path = screenshot->second;
      }
      if (cue_ptr) lo.set_haptics = [cue_ptr](bool on) { cue_ptr->setMuted(!on); };
      if (lesson_check) lo.task = [&lesson_check] { return hudTask(lesson_check->live()); };
      if (const auto* kb = dynamic_cast<const input::KeyboardPilot*>(pilot.get()))
        lo.flight_mode = [kb] { return std::string(input::flightModeName(kb->mode())); };
      if (choice.kind == trainer::PilotChoice::Kind::kJoystick && !o.flight_mode.empty())
        lo.flight_mode = [m = o.flight_mode] { return m; };
      lo.results_wait_s = o.results_wait;
      lo.results_screenshot_path = o.results_screenshot;
      out.push_back(&live.emplace(sc, world, sdl_events, lo));
    }
    if (video) {
      if (lesson_check) video->task = [&lesson_check] { return hudTask(lesson_check->live()); };
      out.push_back(&recorder.emplace(sc, world, *video));
    }
    return out;
  };
  // A person at the stick flies in real time; --pace / --realtime pace any pilot.
  const bool interactive = choice.kind == trainer::PilotChoice::Kind::kJoystick ||
                           choice.kind == trainer::PilotChoice::Kind::kKeyboard || o.view;
  // A device in a hand (rumble, force feedback) plays in real time too.
  if (interactive || o.realtime || o.pace || rumble || ff) rq.pace = o.pace.value_or(1.0);
  const auto result = trainer::runRecorded(rq);
  const trainer::ResultsScreen results = trainer::resultsScreen(result.session);
  if (recorder) recorder->finish(&results);
  if (summary_out) *summary_out = result.session.summary;
  if (cue) cue->end(result.session.summary.status == "aborted");  // every device to zero, the end packet
  // A pause of the window stops the clock the pacer follows: its restart is one "overrun" that is no lag.
  const std::int64_t pauses = live ? live->pauses() : 0;
  if (result.pace_overruns > pauses) {
    if (pauses > 0) {  // the worst lag may be a pause's: not said
      std::fprintf(stderr,
                   "pavtrainer: fell behind real time %lld times (the window's %lld pauses not counted)\n",
                   static_cast<long long>(result.pace_overruns - pauses), static_cast<long long>(pauses));
    } else {
      std::fprintf(stderr, "pavtrainer: fell behind real time %lld times (worst %.3f s)\n",
                   static_cast<long long>(result.pace_overruns), result.pace_max_lag_s);
    }
  }
  if (!o.plot.empty()) trainer::writeFlightPlot(result.session, o.plot);
  if (!o.sets.empty()) {
    std::printf("what-if      %s, with", rq.what_if == "closed_loop"
                                             ? "closed loop (the pilot flew the changed scenario)"
                                             : "open loop (the replayed stick does not react to the change)");
    for (const auto& s : o.sets) std::printf(" %s", s.c_str());
    std::printf("\n");
  }
  printSummary(result.session, o.record, result.frames);
  printDebrief(result.session);
  if (!o.plot.empty()) std::printf("plot         %s\n", o.plot.c_str());
  if (recorder) {
    std::printf("video        %s (%lld frames at %g fps, %dx%d)\n", video->path.c_str(),
                static_cast<long long>(recorder->frames()), video->fps, video->width, video->height);
  }
  if (result.signal) return 128 + result.signal;
  if (live) {
    // The window stays on the results until the trainee leaves it: retry, watch the replay, or quit.
    auto screen = results;
    screen.keys = "[R] retry   [P] watch the replay   [Q] quit";
    auto next = live->showResults(screen);
    std::optional<trainer::World> replay_world;  // the flight's world ended with it: built again to replay
    while (next == trainer::ResultsChoice::kReplay) {
      if (!replay_world) replay_world.emplace(trainer::buildWorld(result.session.scenario));
      live->playBack(result.session, *replay_world);
      next = live->showResults(screen);
    }
    if (choice_out) *choice_out = next;
  }
  // A failed lesson is a failure of the command (a script or a course runner sees it), except inside a batch,
  // where the cell flew and its result is data.
  const auto& l = result.session.summary.lesson;
  return l && !l->passed && !o.batch_cell ? kExitLessonFailed : 0;
}

// fly, again while the trainee asks for a retry on the results screen (each attempt its own record).
int flyAttempts(FlyOptions o) {
  const std::string record = o.record;
  for (int attempt = 1;; ++attempt) {
    o.attempt = attempt;
    o.record = retryPath(record, attempt);
    auto choice = trainer::ResultsChoice::kQuit;
    const int rc = fly(o, nullptr, &choice);
    if (choice != trainer::ResultsChoice::kRetry) return rc;
    std::printf("retry        attempt %d\n", attempt + 1);
  }
}

}  // namespace

namespace {

CLI::App* addFlyOptions(CLI::App& app, const std::shared_ptr<FlyOptions>& o) {
  auto* c =
      app.add_subcommand("fly", "fly a scenario headless: scripted pilot, gamepad, pilot script or replay");
  c->add_option("--scenario", o->scenario, "scenario JSON, or a built-in name (paper-headon, ...)");
  c->add_option("--lesson", o->lesson,
                "fly a lesson (a file or a built-in name: pavtrainer lessons): its scenario, task and score");
  c->add_option("--record", o->record, "write the session JSON here (journal beside it while flying)");
  c->add_option("--plot", o->plot, "forces, control inputs and position over time as a PNG (Figs 7-9)");
  c->add_option("--duration", o->duration, "simulated seconds (overrides the scenario)");
  c->add_option("--seed", o->seed, "seed for the world's random points (overrides the scenario)");
  c->add_option("--sensor", o->sensor, "stereo | depth | points (overrides the scenario's sensor.type)");
  c->add_option("--participant", o->participant,
                "participant id for the session header; operator scripts: the simulated participant");
  c->add_option(
      "--condition", o->condition,
      "condition label (analyze groups by it); one naming the assist or haptics must agree with them");
  c->add_option(
      "--participant-seed", o->participant_seed,
      "seed the simulated participants' noise comes from (default: --seed); the world keeps --seed");
  c->add_option("--pace", o->pace,
                "run at this multiple of real time (1 = live); default: as fast as possible");
  c->add_flag("--no-assist", o->no_assist, "fly without the avoidance correction");
  c->add_flag("--overwrite", o->overwrite,
              "replace an existing --record session and discard its left journal");
  c->add_option(
      "--pilot", o->pilot,
      "cruise (default) | joystick[:INDEX] | keyboard (with --view) | script:FILE|NAME | replay:SESSION");
  c->add_option("--stick", o->stick_config,
                "stick configuration JSON or built-in name (axes, deadzone, expo, ...)");
  c->add_option("--mappings", o->mappings, "extra SDL mapping file(s), GUID,name,mapping lines");
  c->add_flag("--realtime", o->realtime, "pace a scripted pilot at wall-clock speed too (= --pace 1)");
  c->add_option("--haptics", o->haptics,
                "haptic cue law: force | stiffness | vibration | off (haptics/README.md)");
  c->add_option("--haptics-udp", o->haptics_udp,
                "stream the cue as UDP packets to HOST:PORT (or PORT: 127.0.0.1) every control tick");
  c->add_option("--haptics-rumble", o->haptics_rumble,
                "play the cue on this gamepad's rumble motors (devices lists them)");
  c->add_option("--haptics-ff", o->haptics_ff,
                "play the cue on this SDL force-feedback stick (haptic device index)");
  c->add_option(
      "--set", o->sets,
      "closed-loop what-if: change a scenario parameter before flying, e.g. field.mu=40 (repeatable)");
  c->add_flag("--view", o->view,
              "fly in a live window: chase, first-person and top-down views with a HUD (needs a display; "
              "docs/view.md)");
  c->add_option("--view-size", o->view_size, "the window's size, WIDTHxHEIGHT (even; default 960x540)");
  c->add_option("--screenshot-at", o->screenshot_at,
                "with --view: write the window's frame at simulated time T "
                "as a PNG (T:FILE.png)");
  c->add_option(
      "--flight-mode", o->flight_mode,
      "--pilot keyboard|joystick: altitude (the keyboard's default: the throttle commands a climb rate, "
      "centred holds the altitude) | position (also: roll/pitch command a speed, released brake to a "
      "hover) | manual (raw sticks, a pad's default); the keyboard's M cycles them");
  c->add_option("--results-wait", o->results_wait,
                "with --view: the results screen closes after S seconds (default: it waits for a key)");
  c->add_option("--results-screenshot", o->results_screenshot, "with --view: the results screen as a PNG");
  c->add_option("--video", o->video, "render the flight as an H.264 MP4 (headless, the view and HUD)");
  c->add_option("--video-fps", o->video_fps, "the video's frames per simulated second (default 30)");
  c->add_option("--video-size", o->video_size,
                "the video's size, WIDTHxHEIGHT, both even (default 1280x720)");
  c->add_option("--video-view", o->video_view, "chase (default) | first-person | top-down");
  c->add_flag("--end-on-collision", o->end_on_collision,
              "end the session at the first impact (obstacle or ground): status crashed");
  c->add_option(
      "--study", o->study,
      "a batch cell's header stamp NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH (pavtrainer batch writes it)");
  return c;
}

}  // namespace

Command addFlyCommand(CLI::App& app) {
  auto o = std::make_shared<FlyOptions>();
  auto* c = addFlyOptions(app, o);
  return {c, [o] { return flyAttempts(*o); }};
}

int runFlyCommandLine(const std::vector<std::string>& args, recordings::Summary* summary) {
  // The same parser and the same function as `pavtrainer fly ARGS...`: a batch cell is that command.
  CLI::App app{"pavtrainer"};
  auto o = std::make_shared<FlyOptions>();
  addFlyOptions(app, o);
  app.require_subcommand(1);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw recordings::ConfigError("(batch cell)", "fly", e.what(), "is not a valid fly command line");
  }
  o->batch_cell = true;
  return fly(*o, summary);
}

Command addDevicesCommand(CLI::App& app) {
  auto mappings = std::make_shared<std::vector<std::string>>();
  auto* c = app.add_subcommand("devices", "list the joysticks and gamepads connected");
  c->add_option("--mappings", *mappings, "extra SDL mapping file(s)");
  return {c, [mappings] {
            std::vector<std::pair<std::string, std::string>> inputs;
            for (const auto& m : *mappings) inputs.emplace_back("--mappings", m);
            checkFiles(inputs, {});
            const auto list = input::listDevices(mappingFiles(*mappings));
            if (list.empty()) std::printf("no joystick or gamepad connected\n");
            for (const auto& d : list) {
              std::printf("%d  %s  guid %s  %s  (%d axes, %d buttons, %d hats)\n", d.index, d.name.c_str(),
                          d.guid.c_str(),
                          d.game_controller ? "gamepad (mapped)" : "joystick (raw axes, no mapping)", d.axes,
                          d.buttons, d.hats);
            }
            return 0;
          }};
}

}  // namespace pav::cli

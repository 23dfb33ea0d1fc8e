// pavtrainer fly, devices: fly a scenario with a scripted pilot, a gamepad, a pilot script or a replay.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <tuple>

#include "core/check.hpp"
#include "core/random.hpp"
#include "core/text.hpp"
#include "haptics/sdl_sinks.hpp"
#include "haptics/udp_sink.hpp"
#include "input/joystick.hpp"
#include "input/keyboard_pilot.hpp"
#include "recordings/analysis/tlx_model.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/render/charts/flight_plot.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/session/haptic_cue.hpp"
#include "trainer/session/lesson.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/session/sagat_probes.hpp"
#include "trainer/study/study.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/video.hpp"

namespace pav::cli {
namespace {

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
  WindowArgs window;  // --view: the live window
  std::string screenshot_at;         // T:FILE.png
  VideoArgs video;                   // --video FILE.mp4
  std::string flight_mode;           // --flight-mode: the keyboard's or a pad's assisted mode
  int attempt = 1;                   // the results screen's retry: the attempt's number
  std::string tlx;                   // --tlx raw|weighted: the NASA-TLX after the flight (docs/studies.md)
  std::string sagat, sagat_queries;  // --sagat, --sagat-queries: SAGAT freeze probes (docs/studies.md)
};

/// Exit status of a flight whose lesson was failed (docs/lessons.md): the session is recorded as usual.
constexpr int kExitLessonFailed = 3;

using recordings::ConfigError;
using Kind = trainer::PilotChoice::Kind;

// --study as the header's study stamp (docs/studies.md).
recordings::StudyStamp parseStudy(const std::string& text) {
  recordings::StudyStamp st;
  const std::vector<std::string> parts = core::splitAt(text, ':');
  const auto hex16 = [](const std::string& h) {
    return h.size() == 16 && h.find_first_not_of("0123456789abcdef") == std::string::npos;
  };
  if ((parts.size() != 4 && parts.size() != 5) || parts[0].empty() || !hex16(parts[1]) || !hex16(parts[3])) {
    throw ConfigError("(command line)", "--study", text,
                      "must be NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH[:POSITION] (16 hex digits each hash)");
  }
  st.experiment = parts[0];
  st.experiment_hash = parts[1];
  st.cell = study::parseUnsigned("--study", parts[2]);
  st.config_hash = parts[3];
  if (parts.size() == 5) st.position = study::parseUnsigned("--study", parts[4]);  // the condition's place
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

// --lesson: the lesson's scenario and (without --pilot) the pilot that passes it; then the scenario as a
// path (a built-in name resolved) and the pilot's default.
std::optional<LessonPlan> planFlight(FlyOptions& o) {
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
  o.scenario = trainer::resolveDataFile("--scenario", o.scenario, "scenarios");
  return lesson;
}

std::vector<std::pair<std::string, std::string>> flightInputs(const FlyOptions& o,
                                                              const trainer::PilotChoice& choice) {
  std::vector<std::pair<std::string, std::string>> inputs = {{"--scenario", o.scenario}};
  if (choice.kind == Kind::kReplay) inputs.emplace_back("--pilot", choice.file);
  if (choice.kind == Kind::kScript)
    inputs.emplace_back("--pilot", trainer::resolveDataFile("--pilot script", choice.file, "pilots"));
  if (!o.stick_config.empty())
    inputs.emplace_back("--stick", trainer::resolveDataFile("--stick", o.stick_config, "input"));
  for (const auto& m : o.mappings) inputs.emplace_back("--mappings", m);
  return inputs;
}

// What fly shows besides the session: the window (its size, a screenshot) and the video.
struct Display {
  std::optional<std::pair<double, std::string>> screenshot;
  std::optional<std::pair<int, int>> view_size;
  std::optional<trainer::VideoOptions> video;
};

// The live view and the video, checked before anything is read or flown (no display: exit 2).
Display checkDisplay(const FlyOptions& o, const trainer::PilotChoice& choice) {
  const bool view = o.window.view;
  if (choice.kind == Kind::kKeyboard && !view)
    throw ConfigError("(command line)", "--pilot", o.pilot,
                      "keyboard needs --view (its keys come from the window)");
  if (!o.flight_mode.empty() && choice.kind != Kind::kKeyboard && choice.kind != Kind::kJoystick)
    throw ConfigError("(command line)", "--flight-mode", o.flight_mode, "needs --pilot keyboard or joystick");
  if ((o.window.results_wait_s || !o.window.results_screenshot.empty()) && !view)
    throw ConfigError("(command line)", o.window.results_wait_s ? "--results-wait" : "--results-screenshot",
                      o.window.results_screenshot, "needs --view");
  if (!o.screenshot_at.empty() && !view)
    throw ConfigError("(command line)", "--screenshot-at", o.screenshot_at, "needs --view");
  Display d;
  if (!o.screenshot_at.empty()) d.screenshot = trainer::parseScreenshotAt(o.screenshot_at);
  if (view) d.view_size = checkWindow(o.window);
  d.video = videoOptions(o.video);
  return d;
}

haptics::Law hapticsLaw(const std::string& name) {
  haptics::Law law;
  if (!haptics::lawFromName(name, law))
    throw ConfigError("(command line)", "--haptics", name,
                      "must be force, stiffness, vibration, filter or off");
  return law;
}

// The file, then --set, then the dedicated options (--sensor, --duration, --no-assist, --seed) on top; what
// the display needs of the flight checked against it.
recordings::Scenario flightScenario(const FlyOptions& o, const std::optional<LessonPlan>& lesson,
                                    const Display& d) {
  auto scenario = recordings::loadScenario(o.scenario);
  if (!o.sets.empty()) scenario = recordings::applyOverrides(scenario, o.sets);
  if (lesson) trainer::applyLesson(lesson->spec, scenario);  // its duration and forced assist
  if (!o.haptics.empty()) scenario.haptics.law = hapticsLaw(o.haptics);
  applySensor(scenario, o.sensor);
  applyDuration(scenario, o.duration);
  if (d.video) trainer::checkVideoFlight(*d.video, scenario.duration_s);
  if (d.screenshot && d.screenshot->first > scenario.duration_s)
    throw ConfigError("(command line)", "--screenshot-at", o.screenshot_at,
                      "T is past the end of the flight (" + std::to_string(scenario.duration_s) +
                          " s): it would never be taken");
  if (o.pace && !(std::isfinite(*o.pace) && *o.pace > 0))
    throw ConfigError("(command line)", "--pace", std::to_string(*o.pace), "must be > 0 (1 = real time)");
  if (o.no_assist) scenario.assist = false;
  if (!o.seed.empty()) scenario.seed = study::parseUnsigned("--seed", o.seed);
  if (const std::string w = recordings::filterSpacingWarning(scenario); !w.empty())
    std::fprintf(stderr, "pavtrainer: warning: %s: %s\n", o.scenario.c_str(), w.c_str());
  return scenario;
}

// The haptic cue's devices.
struct CueSinks {
  std::optional<haptics::UdpCueSink> udp;
  std::optional<haptics::RumbleSink> rumble;
  std::optional<haptics::ForceFeedbackSink> ff;
  std::vector<haptics::CueSink*> list() {
    std::vector<haptics::CueSink*> sinks;
    if (udp) sinks.push_back(&*udp);
    if (rumble) sinks.push_back(&*rumble);
    if (ff) sinks.push_back(&*ff);
    return sinks;
  }
};

// What a flight holds while it flies, made in this order and unmade in the reverse: the SDL pump outlives
// its subscribers (the pilot, the devices, the window).
struct Flight {
  Flight(const FlyOptions& options, const std::optional<LessonPlan>& l, const trainer::PilotChoice& c,
         const Display& d)
      : o(options), lesson(l), choice(c), display(d) {}
  const FlyOptions& o;
  const std::optional<LessonPlan>& lesson;
  const trainer::PilotChoice& choice;
  const Display& display;
  recordings::Scenario scenario;
  bool haptics_on = false;
  std::uint64_t participant_seed = 0;
  std::string participant_id;  // the header's (a simulated participant's id)
  trainer::PilotOptions pilot_options;
  input::SdlEventPump sdl_events;
  std::unique_ptr<input::Pilot> pilot;
  std::optional<trainer::PumpSdlEvents> pump;  // nothing to do without SDL subscribers
  CueSinks sinks;
  std::optional<trainer::HapticsCue> cue;
  std::optional<trainer::LessonCheck> lesson_check;
  std::optional<trainer::ProgressBar> progress_bar;
  std::optional<trainer::LiveView> live;
  std::optional<trainer::VideoRecorder> recorder;
  std::optional<recordings::SagatPlan> sagat_plan;  // --sagat, or the lesson's probes
  std::optional<trainer::ModelSagatAnswerer> sagat_model;
  std::optional<trainer::WindowSagatAnswerer> sagat_window;
  std::optional<trainer::SagatProbes> sagat;
};

// The labels agree with what is flown (haptics: none in a plain fly; a haptic component names its law); the
// pilot made; the cue's devices opened before anything is recorded (an unresolvable host or a bad port is
// exit 2 with nothing written).
void preparePilot(Flight& f) {
  const auto& o = f.o;
  f.haptics_on = f.scenario.haptics.law != haptics::Law::kOff;
  trainer::checkCondition(o.condition, f.scenario.assist,
                          f.haptics_on ? haptics::lawName(f.scenario.haptics.law) : "none");
  f.participant_seed = o.participant_seed.empty()
                           ? f.scenario.seed
                           : study::parseUnsigned("--participant-seed", o.participant_seed);
  // --flight-mode wins over the lesson's (a novice lesson starts in position mode).
  f.pilot_options = {mappingFiles(o.mappings), o.stick_config, o.participant,
                     trainer::startFlightMode(f.choice, o.flight_mode, f.lesson ? &f.lesson->spec : nullptr)};
  f.pilot = trainer::makePilot(f.choice, f.scenario, f.pilot_options, f.sdl_events, f.participant_seed);
  f.pump.emplace(f.sdl_events);
  if ((!o.haptics_udp.empty() || o.haptics_rumble || o.haptics_ff) && !f.haptics_on) {
    throw ConfigError(
        "(command line)",
        !o.haptics_udp.empty() ? "--haptics-udp"
        : o.haptics_rumble     ? "--haptics-rumble"
                               : "--haptics-ff",
        o.haptics_udp,
        "needs a haptic law (--haptics force|stiffness|vibration|filter, or the scenario's haptics.law)");
  }
  if (!o.haptics_udp.empty())
    f.sinks.udp.emplace(haptics::parseEndpoint(o.haptics_udp, "--haptics-udp"), f.scenario.haptics);
  if (o.haptics_rumble) f.sinks.rumble.emplace(f.sdl_events, *o.haptics_rumble);
  if (o.haptics_ff) f.sinks.ff.emplace(f.sdl_events, *o.haptics_ff);
}

// The components fly adds (the SDL pump, the cue, the lesson, the progress bar) and how the session is
// recorded: the path, the header's stamp and the pilot's provenance.
trainer::RecordedRequest flightRequest(Flight& f) {
  const auto& o = f.o;
  trainer::RecordedRequest rq;
  rq.scenario = f.scenario;
  rq.pilot = f.pilot.get();
  rq.components.push_back(&*f.pump);
  if (f.haptics_on)
    rq.components.push_back(
        &f.cue.emplace(f.scenario.haptics, f.scenario.control_hz, f.pilot.get(), f.sinks.list()));
  if (f.lesson) rq.components.push_back(&f.lesson_check.emplace(f.lesson->spec, f.scenario));
  rq.lesson = f.lesson_check ? &*f.lesson_check : nullptr;
  // A headless run shows its progress on a terminal (nothing on a pipe or a file).
  if (f.choice.kind != Kind::kJoystick && !o.batch_cell)
    rq.components.push_back(&f.progress_bar.emplace(2, f.scenario.duration_s));
  // A batch cell stopped by a signal (preemption, scancel) must not leave a complete "aborted" session that a
  // resumed study would take as done: without handlers it dies, and its journal makes the cell fly again.
  rq.handle_signals = !o.batch_cell;
  rq.record_path = o.record;
  rq.overwrite = o.overwrite;
  // Only the plot and the window's replay need them in memory; the session streams to disk.
  rq.keep_frames = !o.plot.empty() || o.window.view;
  rq.end_on_collision = o.end_on_collision;
  rq.stamp = {o.scenario, o.participant, o.condition, {}, o.sets, std::nullopt};
  if (!o.study.empty()) rq.stamp.study = parseStudy(o.study);
  recordings::Session provenance;
  trainer::recordPilotProvenance(f.choice, f.pilot_options, f.participant_seed, provenance);
  if (provenance.participant_model) rq.stamp.participant = provenance.participant_model->id;
  f.participant_id = rq.stamp.participant;
  rq.pilot_script_path = provenance.pilot_script_path;
  rq.pilot_script_json = provenance.pilot_script_json;
  rq.participant_model = provenance.participant_model;
  // A scripted or live pilot flies the changed scenario and reacts to it; a replayed stick cannot.
  if (!o.sets.empty()) rq.what_if = f.choice.kind == Kind::kReplay ? "open_loop" : "closed_loop";
  // A person at the stick flies in real time, and a device in a hand (rumble, force feedback) plays in real
  // time too; --pace / --realtime pace any pilot.
  const bool interactive =
      f.choice.kind == Kind::kJoystick || f.choice.kind == Kind::kKeyboard || o.window.view;
  if (interactive || o.realtime || o.pace || f.sinks.rumble || f.sinks.ff) rq.pace = o.pace.value_or(1.0);
  return rq;
}

// --sagat (or the lesson's probes): when they come and what they ask, checked before anything is flown; a
// person answers in the window, else the simulated participant's model (docs/studies.md).
void planSagat(Flight& f, const trainer::RecordedRequest& rq) {
  const auto& o = f.o;
  const bool own = !o.sagat.empty() || !o.sagat_queries.empty();
  const std::string when = own || !f.lesson ? o.sagat : f.lesson->spec.sagat;
  const std::string what = own || !f.lesson ? o.sagat_queries : f.lesson->spec.sagat_queries;
  if (when.empty() && what.empty()) return;
  const auto plan = recordings::parseSagatOptions(when, what);
  const char* option = own ? "--sagat" : "the lesson's sagat";
  const std::string shown = own ? when : o.lesson;
  const double last = plan.random_count > 0 ? plan.random_max_s : plan.times_s.back();
  if (last > f.scenario.duration_s)
    throw ConfigError("(command line)", option, shown,
                      "a probe time is past the end of the flight (" + core::shown(f.scenario.duration_s) +
                          " s): it would never be asked");
  if (!o.window.view && !rq.participant_model) {
    if (own)
      throw ConfigError(
          "(command line)", option, shown,
          "needs --view (a person answers in the window) or a simulated participant (an operator "
          "script's --pilot: its model answers)");
    // A lesson flown headless by its scripted pilot (a course check): nobody to ask, the flight the same.
    std::fprintf(stderr,
                 "pavtrainer: warning: %s: the lesson's SAGAT probes are not asked: nobody answers them here "
                 "(no --view, and the pilot is no simulated participant)\n",
                 o.lesson.c_str());
    return;
  }
  f.sagat_plan = plan;
}

// The probes, once the world is built: the window's answerer when there is one, else the model's.
trainer::SagatProbes& makeSagatProbes(Flight& f, const recordings::Scenario& sc,
                                      const trainer::World& world) {
  trainer::SagatAnswerer* answerer = nullptr;
  if (f.live) {
    answerer = &f.sagat_window.emplace(*f.live);
  } else {
    // The task by its scenario's name (a lesson's too), as the TLX model: the same answers wherever the files
    // are.
    answerer = &f.sagat_model.emplace(
        recordings::SagatModelInput{f.participant_id, f.participant_seed, f.o.condition, sc.name});
  }
  const auto times = recordings::sagatTimes(*f.sagat_plan, core::mixSeed(sc.seed, f.participant_seed));
  return f.sagat.emplace(times, trainer::sagatQueriesFor(*f.sagat_plan, sc, world), sc, world, *answerer);
}

// The window and the video draw the compiled world: made once runRecorded has built it.
trainer::WorldComponents worldComponents(Flight& f) {
  return [&f](const recordings::Scenario& sc, const trainer::World& world) {
    const auto& o = f.o;
    std::vector<trainer::SessionComponent*> out;
    if (o.window.view) {
      trainer::LiveViewOptions lo;
      std::tie(lo.width, lo.height) = *f.display.view_size;
      if (f.display.screenshot) {
        lo.screenshot_t_s = f.display.screenshot->first;
        lo.screenshot_path = f.display.screenshot->second;
      }
      if (f.cue) lo.set_haptics = [cue = &*f.cue](bool on) { cue->setMuted(!on); };
      if (f.lesson_check) lo.task = [&f] { return hudTask(f.lesson_check->live()); };
      if (f.pilot->flightMode()) {  // the keyboard, a pad: the mode flown now (M, a pad's A switch it)
        lo.flight_mode = [p = f.pilot.get()] {
          const auto mode = p->flightMode();
          return mode ? std::string(input::flightModeName(*mode)) : std::string();
        };
      }
      lo.results_wait_s = o.window.results_wait_s;
      lo.results_screenshot_path = o.window.results_screenshot;
      out.push_back(&f.live.emplace(sc, world, f.sdl_events, lo));
    }
    if (f.sagat_plan) out.push_back(&makeSagatProbes(f, sc, world));
    if (f.display.video) {
      auto video = *f.display.video;
      if (f.lesson_check) video.task = [&f] { return hudTask(f.lesson_check->live()); };
      out.push_back(&f.recorder.emplace(sc, world, video));
    }
    return out;
  };
}

// A pause of the window stops the clock the pacer follows: its restart is one "overrun" that is no lag.
void warnPaceOverruns(const Flight& f, const trainer::RecordedResult& result) {
  const std::int64_t pauses = f.live ? f.live->pauses() : 0;
  if (result.pace_overruns <= pauses) return;
  if (pauses > 0) {  // the worst lag may be a pause's: not said
    std::fprintf(stderr,
                 "pavtrainer: fell behind real time %lld times (the window's %lld pauses not counted)\n",
                 static_cast<long long>(result.pace_overruns - pauses), static_cast<long long>(pauses));
  } else {
    std::fprintf(stderr, "pavtrainer: fell behind real time %lld times (worst %.3f s)\n",
                 static_cast<long long>(result.pace_overruns), result.pace_max_lag_s);
  }
}

// The plot written, then what fly prints: the what-if, the summary, the debrief, the plot and the video.
void reportFlight(const Flight& f, const trainer::RecordedRequest& rq,
                  const trainer::RecordedResult& result) {
  const auto& o = f.o;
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
  if (f.recorder) {
    const auto& v = *f.display.video;
    std::printf("video        %s (%lld frames at %g fps, %dx%d)\n", v.path.c_str(),
                static_cast<long long>(f.recorder->frames()), v.fps, v.width, v.height);
  }
}

// The window stays on the results until the trainee leaves it: retry, watch the replay, or quit.
trainer::ResultsChoice stayOnResults(Flight& f, const recordings::Session& session,
                                     const trainer::ResultsScreen& results) {
  auto screen = results;
  screen.keys = "[R] retry   [P] watch the replay   [Q] quit";
  auto next = f.live->showResults(screen);
  std::optional<trainer::World> replay_world;  // the flight's world ended with it: built again to replay
  while (next == trainer::ResultsChoice::kReplay) {
    if (!replay_world) replay_world.emplace(trainer::buildWorld(session.scenario));
    f.live->playBack(session, *replay_world);
    next = f.live->showResults(screen);
  }
  return next;
}

// --tlx: answered in the window, or by the simulated participant's model (docs/studies.md); checked before
// anything is flown.
void checkTlxOption(const FlyOptions& o, const trainer::RecordedRequest& rq) {
  if (o.tlx.empty()) return;
  if (o.tlx != "raw" && o.tlx != "weighted")
    throw ConfigError("(command line)", "--tlx", o.tlx,
                      "must be raw (the six ratings) or weighted (also the 15 pairwise comparisons)");
  if (!o.window.view && !rq.participant_model)
    throw ConfigError("(command line)", "--tlx", o.tlx,
                      "needs --view (a person answers in the window) or a simulated participant (an operator "
                      "script's --pilot: its model answers)");
}

// The NASA-TLX after the flight, before the results screen, added to the recorded session.
std::optional<recordings::Tlx> askTlx(Flight& f, const trainer::RecordedRequest& rq,
                                      const trainer::RecordedResult& result) {
  const auto& o = f.o;
  if (o.tlx.empty()) return std::nullopt;
  std::optional<recordings::Tlx> tlx;
  if (f.live) {
    tlx = f.live->askTlx(o.tlx == "weighted");
  } else {
    const auto& h = result.session;
    // The task by its scenario's name (a lesson's too): the same answers wherever the files are.
    tlx = recordings::simulatedTlx(h.summary, {rq.stamp.participant, f.participant_seed, o.condition,
                                               h.scenario.name, o.tlx == "weighted"});
  }
  if (!tlx) {
    std::printf("tlx          not answered\n");
    return tlx;
  }
  if (!o.record.empty()) recordings::addTlxToSession(o.record, *tlx);
  std::printf("tlx          raw %.1f", recordings::tlxRaw(tlx->ratings));
  if (tlx->weights) std::printf(", weighted %.1f", recordings::tlxWeighted(tlx->ratings, *tlx->weights));
  std::printf(" (%s)\n", tlx->source == "model" ? "the simulated participant's model" : "answered");
  return tlx;
}

// The probes' answers into the recorded session, and a line of what fly prints.
void writeSagat(const Flight& f) {
  const auto& g = f.sagat->result();
  if (!f.o.record.empty()) recordings::addSagatToSession(f.o.record, g);
  std::size_t items = 0, right = 0;
  for (const auto& p : g.probes) {
    items += p.items.size();
    for (const auto& it : p.items) right += recordings::sagatCorrect(it) ? 1 : 0;
  }
  std::printf("sagat        %zu of %zu answers right in %zu probes (%s)\n", right, items, g.probes.size(),
              g.source == "model" ? "the simulated participant's model" : "asked in the window");
}

int fly(FlyOptions o, recordings::Summary* summary_out = nullptr,
        trainer::ResultsChoice* choice_out = nullptr) {
  const auto lesson = planFlight(o);
  const auto choice = trainer::parsePilotChoice(o.pilot);
  const auto inputs = flightInputs(o, choice);
  const Display display = checkDisplay(o, choice);
  checkFiles(inputs,
             {{"--record", o.record, recordings::OutputKind::kSessionWithJournal},
              {"--plot", o.plot, recordings::OutputKind::kDerived},
              {"--screenshot-at", display.screenshot ? display.screenshot->second : "",
               recordings::OutputKind::kDerived},
              {"--video", o.video.path, recordings::OutputKind::kDerived}},
             o.overwrite);
  Flight f(o, lesson, choice, display);
  f.scenario = flightScenario(o, lesson, display);
  preparePilot(f);
  auto rq = flightRequest(f);
  checkTlxOption(o, rq);
  planSagat(f, rq);
  rq.world_components = worldComponents(f);
  auto result = trainer::runRecorded(rq);
  if (f.sagat) result.session.sagat = f.sagat->result();  // the results screen's awareness line
  const trainer::ResultsScreen results = trainer::resultsScreen(result.session);
  if (f.recorder) f.recorder->finish(&results);
  if (summary_out) *summary_out = result.session.summary;
  if (f.cue) f.cue->end(result.session.summary.status == "aborted");  // every device to zero, the end packet
  warnPaceOverruns(f, result);
  reportFlight(f, rq, result);
  if (result.signal) return 128 + result.signal;
  if (f.sagat) writeSagat(f);
  if (result.session.summary.status != "aborted") askTlx(f, rq, result);
  if (f.live) {
    const auto next = stayOnResults(f, result.session, results);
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

void addPilotOptions(CLI::App& c, FlyOptions& o) {
  auto* g = c.add_option_group("Pilot", "who flies, and the session header's participant and condition");
  g->add_option(
      "--pilot", o.pilot,
      "cruise (default) | joystick[:INDEX] | keyboard (with --view) | script:FILE|NAME | replay:SESSION");
  g->add_option("--stick", o.stick_config,
                "stick configuration JSON or built-in name (axes, deadzone, expo, ...)");
  g->add_option("--mappings", o.mappings, "extra SDL mapping file(s), GUID,name,mapping lines");
  g->add_option(
      "--flight-mode", o.flight_mode,
      "--pilot keyboard|joystick: altitude (the keyboard's default: the throttle commands a climb rate, "
      "centred holds the altitude) | position (also: roll/pitch command a speed, released brake to a "
      "hover) | manual (raw sticks, a pad's default); wins over a lesson's flight_mode; M (a pad's A) "
      "cycles them in flight");
  g->add_option("--participant", o.participant,
                "participant id for the session header; operator scripts: the simulated participant");
  g->add_option(
      "--participant-seed", o.participant_seed,
      "seed the simulated participants' noise comes from (default: --seed); the world keeps --seed");
  g->add_option("--tlx", o.tlx,
                "raw | weighted: the NASA-TLX after the flight (in the window with --view, else a simulated "
                "participant's model answers), stored in the session");
  g->add_option(
      "--sagat", o.sagat,
      "SAGAT freeze probes at T1,T2,... s or random:COUNT:MIN:MAX (seeded): the simulation freezes, "
      "the queries are answered (in the window with --view, else by a simulated participant's "
      "model) and scored; stored in the session (docs/studies.md)");
  g->add_option("--sagat-queries", o.sagat_queries,
                "what each probe asks: obstacle,traffic,gate,altitude (default: every one the scenario has)");
  g->add_option(
      "--condition", o.condition,
      "condition label (analyze groups by it); one naming the assist or haptics must agree with them");
}

void addHapticsOptions(CLI::App& c, FlyOptions& o) {
  auto* g = c.add_option_group("Haptics", "the haptic cue and its devices (haptics/README.md)");
  g->add_option("--haptics", o.haptics,
                "haptic cue law: force | stiffness | vibration | off (haptics/README.md)");
  g->add_option("--haptics-udp", o.haptics_udp,
                "stream the cue as UDP packets to HOST:PORT (or PORT: 127.0.0.1) every control tick");
  g->add_option("--haptics-rumble", o.haptics_rumble,
                "play the cue on this gamepad's rumble motors (devices lists them)");
  g->add_option("--haptics-ff", o.haptics_ff,
                "play the cue on this SDL force-feedback stick (haptic device index)");
}

CLI::App* addFlyOptions(CLI::App& app, const std::shared_ptr<FlyOptions>& o) {
  auto* c =
      app.add_subcommand("fly", "fly a scenario headless: scripted pilot, gamepad, pilot script or replay");
  c->add_option("--scenario", o->scenario, "scenario JSON, or a built-in name (paper-headon, ...)");
  c->add_option("--lesson", o->lesson,
                "fly a lesson (a file or a built-in name: pavtrainer lessons): its scenario, task and score");
  addRecordOption(*c, o->record, "write the session JSON here (journal beside it while flying)");
  c->add_flag("--overwrite", o->overwrite,
              "replace an existing --record session and discard its left journal");
  c->add_option("--plot", o->plot, "forces, control inputs and position over time as a PNG (Figs 7-9)");
  c->add_option("--pace", o->pace,
                "run at this multiple of real time (1 = live); default: as fast as possible");
  c->add_flag("--realtime", o->realtime, "pace a scripted pilot at wall-clock speed too (= --pace 1)");
  c->add_option(
      "--study", o->study,
      "a batch cell's header stamp NAME:EXPERIMENT_HASH:CELL:CONFIG_HASH (pavtrainer batch writes it)");
  auto* scenario = addScenarioChoices(*c, o->duration, o->sensor);
  addSeedOption(*scenario, o->seed, "seed for the world's random points (overrides the scenario)");
  scenario->add_flag("--no-assist", o->no_assist, "fly without the avoidance correction");
  addSetOption(*scenario, o->sets, SetScope::kFlight);
  scenario->add_flag("--end-on-collision", o->end_on_collision,
                     "end the session at the first impact (obstacle or ground): status crashed");
  addPilotOptions(*c, *o);
  addHapticsOptions(*c, *o);
  auto* window =
      addWindowOptions(*c, o->window,
                       "fly in a live window: chase, first-person and top-down views with a HUD (needs a "
                       "display; docs/view.md)");
  window->add_option("--screenshot-at", o->screenshot_at,
                     "with --view: write the window's frame at simulated time T as a PNG (T:FILE.png)");
  addVideoOptions(*c, o->video, "the flight");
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

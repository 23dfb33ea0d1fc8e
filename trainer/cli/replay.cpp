// pavtrainer replay, recover: re-fly a session and check it is identical (or a what-if); rebuild a session
// from the journal a crash left behind.
#include "trainer/session/replay.hpp"

#include <cstdio>
#include <filesystem>
#include <tuple>

#include "recordings/analysis/session_read.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/export/mcap_export.hpp"
#include "trainer/session/recorded.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/video.hpp"

namespace pav::cli {
namespace {

using recordings::ConfigError;

struct ReplayOptions {
  std::string session, record;
  std::vector<std::string> sets;
  bool overwrite = false;
  VideoArgs video;    // --video FILE.mp4: the re-flight rendered headless
  WindowArgs window;  // --view: the instructor's debrief in a window (the recorded frames played back)
  std::string mcap, mcap_compression = "zstd";  // --mcap F.mcap: the re-flight with its clouds (docs/mcap.md)
};

// replay --view: the recorded frames in the live view's window, in real time, with the HUD, the pilot's
// stick beside the assisted command and the event timeline (pause, seek, speed, jump to events), then the
// results screen (P plays it again). Nothing is re-simulated and nothing written.
int replayInWindow(const ReplayOptions& o) {
  if (!o.sets.empty() || !o.record.empty() || !o.video.path.empty() || !o.mcap.empty())
    throw ConfigError("(command line)", "--view", o.session,
                      "plays the recording as it is: give it without --set, --record, --video or --mcap");
  const auto size = checkWindow(o.window);
  checkFiles({{"session", o.session}}, {});
  const auto s = recordings::readSession(o.session);
  const auto world = trainer::buildWorld(s.scenario);
  input::SdlEventPump pump;
  trainer::LiveViewOptions lo;
  std::tie(lo.width, lo.height) = size;
  lo.results_wait_s = o.window.results_wait_s;
  lo.results_screenshot_path = o.window.results_screenshot;
  trainer::LiveView view(s.scenario, world, pump, lo);
  auto screen = trainer::resultsScreen(s);
  screen.keys = "[P] play it again   [Q] quit";
  auto choice = trainer::ResultsChoice::kReplay;
  while (choice != trainer::ResultsChoice::kQuit) {
    view.playBack(s, world);
    choice = view.showResults(screen);
  }
  std::printf("replayed     %s in the window (%zu frames, %zu events)\n", o.session.c_str(), s.frames.size(),
              s.events.size());
  return 0;
}

// The outputs and their options, checked before the session is read.
trainer::McapOptions checkReplay(const ReplayOptions& o) {
  checkFiles({{"session", o.session}},
             {{"--record", o.record, recordings::OutputKind::kSession},
              {"--video", o.video.path, recordings::OutputKind::kDerived},
              {"--mcap", o.mcap, recordings::OutputKind::kDerived}},
             o.overwrite);
  trainer::McapOptions mcap_options;
  try {
    mcap_options.compression = mcap::compressionFromName(o.mcap_compression);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("(command line)", "--mcap-compression", o.mcap_compression, e.what());
  }
  if (!o.sets.empty() && o.record.empty()) {
    throw ConfigError("(command line)", "--record", "",
                      "is required with --set: the what-if flight is a new session");
  }
  return mcap_options;
}

// What the re-flight records besides the session: the video, the MCAP (the recorded header's fields, the
// scenario as re-flown).
struct ReplayOutputs {
  std::optional<trainer::VideoOptions> video;
  trainer::McapOptions mcap_options;
  std::optional<trainer::VideoRecorder> recorder;
  std::optional<trainer::McapRecorder> mcap;
};

trainer::WorldComponents outputComponents(const ReplayOptions& o, const recordings::Session& recorded,
                                          ReplayOutputs& out) {
  if (!out.video && o.mcap.empty()) return {};
  return [&o, &recorded, &out](const recordings::Scenario& sc, const trainer::World& world) {
    std::vector<trainer::SessionComponent*> components;
    if (out.video) components.push_back(&out.recorder.emplace(sc, world, *out.video));
    if (!o.mcap.empty()) {
      recordings::Session header = recorded;
      header.frames.clear();
      header.events.clear();
      header.scenario = sc;
      header.replay_of = o.session;
      if (!o.sets.empty()) {
        header.overrides.insert(header.overrides.end(), o.sets.begin(), o.sets.end());
        header.what_if = "open_loop";
      }
      components.push_back(&out.mcap.emplace(o.mcap, header, out.mcap_options));
    }
    return components;
  };
}

void finishOutputs(const ReplayOptions& o, const recordings::Session& recorded,
                   const trainer::ReplayResult& result, ReplayOutputs& out) {
  if (out.mcap) {
    out.mcap->finish();
    std::printf("mcap         %s (%llu clouds, %.1f MB, %s)\n", o.mcap.c_str(),
                static_cast<unsigned long long>(out.mcap->clouds()),
                static_cast<double>(out.mcap->bytes()) / 1e6, o.mcap_compression.c_str());
  }
  if (out.recorder) {
    // The video ends on the results of the flight (a what-if's own: its lesson is not re-scored).
    const auto results = trainer::resultsScreen(o.sets.empty() ? recorded : result.session);
    out.recorder->finish(&results);
    std::printf("video        %s (%lld frames at %g fps, %dx%d)\n", out.video->path.c_str(),
                static_cast<long long>(out.recorder->frames()), out.video->fps, out.video->width,
                out.video->height);
  }
}

// An open-loop what-if: the recorded stick against the changed scenario, and how far it drifted.
void reportWhatIf(const ReplayOptions& o, const recordings::Session& recorded,
                  const trainer::ReplayResult& result) {
  std::printf("what-if      OPEN LOOP: %s re-flown with", o.session.c_str());
  for (const auto& s : o.sets) std::printf(" %s", s.c_str());
  std::printf(
      "\n             the recorded stick, tick by tick: the pilot does not react to the change (a "
      "closed-loop "
      "what-if: fly --set)\n");
  const auto drift = trainer::maxDrift(recorded, result.session);
  if (drift.frames > 0) {
    std::printf("drift        at most %.3f m from the original flight (t = %.2f s)\n", drift.distance_m,
                drift.t_s);
  }
  if (drift.distance_m > trainer::kOpenLoopDriftWarn_m) {
    std::fprintf(stderr,
                 "pavtrainer: warning: the open-loop what-if drifted %.2f m from the original flight (more "
                 "than %.1f m, at t = %.2f s): past that the recorded stick answers a situation the vehicle "
                 "is not in; fly --set flies the change closed loop\n",
                 drift.distance_m, trainer::kOpenLoopDriftWarn_m, drift.t_s);
    std::printf(
        "warning      drifted more than %.1f m from the original: the result mostly measures the "
        "replayed stick, not the change (fly --set for closed loop)\n",
        trainer::kOpenLoopDriftWarn_m);
  }
  printSummary(result.session, o.record);
}

// The identity check: every recorded frame re-flown bit for bit, or the first difference (exit 1).
int reportIdentity(const ReplayOptions& o, const recordings::Session& recorded,
                   const trainer::ReplayResult& result) {
  if (result.first_divergence) {
    std::printf("replay DIVERGES after %zu identical frames: first difference at %s\n",
                result.frames_compared, result.divergence.c_str());
    return 1;
  }
  if (result.aborted) {
    std::printf(
        "replay identical: matched all %zu recorded frames bit for bit (session aborted at t = %.3f s)\n",
        result.frames_compared, result.aborted_at_s);
  } else {
    std::printf("replay identical: %zu of %zu frames bit for bit\n", result.frames_compared,
                recorded.frames.size());
  }
  if (!o.record.empty()) std::printf("recorded     %s\n", o.record.c_str());
  return 0;
}

int replay(const ReplayOptions& o) {
  if (o.window.view) return replayInWindow(o);
  ReplayOutputs out;
  out.video = videoOptions(o.video);
  out.mcap_options = checkReplay(o);
  const auto recorded = recordings::readSession(o.session);
  if (out.video) trainer::checkVideoFlight(*out.video, recorded.scenario.duration_s);
  auto result = trainer::replaySession(recorded, o.sets, outputComponents(o, recorded, out));
  finishOutputs(o, recorded, result, out);
  trainer::stamp(
      result.session,
      {recorded.scenario_path, recorded.participant, recorded.condition, o.session, o.sets, std::nullopt},
      trainer::utcNow());
  if (!o.sets.empty()) result.session.what_if = "open_loop";  // the recorded stick, deaf to the change
  if (!o.record.empty()) recordings::writeSession(result.session, o.record);
  if (!o.sets.empty()) {
    reportWhatIf(o, recorded, result);
    return 0;
  }
  return reportIdentity(o, recorded, result);
}

int recover(const std::string& journal, std::string output, bool overwrite) {
  if (output.empty()) {
    const std::string suffix = ".journal";
    output = journal.size() > suffix.size() && journal.ends_with(suffix)
                 ? journal.substr(0, journal.size() - suffix.size())
                 : journal + ".recovered.json";
  }
  checkFiles({{"journal", journal}}, {{"--out", output, recordings::OutputKind::kSession}}, overwrite);
  if (recordings::journalInUse(journal))
    throw ConfigError(journal, "journal", journal,
                      "is being written by a running process (its flight goes on): nothing recovered; "
                      "recover it once that process has ended");
  // Interrupted (SIGINT, SIGTERM, SIGHUP), the half-written OUTPUT.tmp.PID goes; the journal stays.
  recordings::removeTemporariesOnSignals();
  const auto rec = recordings::recoverJournalTo(journal, output);  // one pass, one frame in memory
  std::printf("recovered    %zu frames and %zu events from %s (%zu lines) -> %s, status aborted\n",
              rec.frames, rec.session.events.size(), journal.c_str(), rec.lines, output.c_str());
  if (rec.torn_last_line) std::printf("torn line    %s\n", rec.torn_detail.c_str());
  return 0;
}

}  // namespace

Command addReplayCommand(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  auto* c = app.add_subcommand("replay",
                               "re-fly a session from its header and pilot inputs; check it is identical");
  c->add_option("session", o->session, "session JSON")->required();
  addSetOption(*c, o->sets, SetScope::kReplay);
  addRecordOption(*c, o->record, "write the re-flown session here");
  c->add_flag("--overwrite", o->overwrite, "replace an existing --record session");
  addVideoOptions(*c, o->video, "the re-flight");
  addWindowOptions(*c, o->window,
                   "the instructor's debrief: play the recording in a window (pause, seek, speed, the event "
                   "timeline), then its results (docs/view.md)");
  c->add_option(
      "--mcap", o->mcap,
      "also write the re-flight as MCAP, with the sensed point cloud at each sensor update (docs/mcap.md)");
  c->add_option("--mcap-compression", o->mcap_compression,
                "the MCAP's chunk compression: zstd (default), lz4 or none");
  return {c, [o] { return replay(*o); }};
}

Command addRecoverCommand(CLI::App& app) {
  auto journal = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto overwrite = std::make_shared<bool>(false);
  auto* c = app.add_subcommand("recover", "rebuild a session from the journal a crash left behind");
  c->add_option("journal", *journal, "OUT.json.journal")->required();
  addOutOption(*c, *output, "session to write (default: the journal's name without .journal)", "--output");
  c->add_flag("--overwrite", *overwrite, "replace an existing --out session");
  return {c, [journal, output, overwrite] { return recover(*journal, *output, *overwrite); }};
}

}  // namespace pav::cli

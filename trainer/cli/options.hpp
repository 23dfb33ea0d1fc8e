// The options that more than one subcommand takes, each declared once here (one name, one default, one help
// text): the what-if --set, --seed, the video and the window options, the main output, the safety suite's
// options. A subcommand's own options stay in its file.
//
// The main output's name, the same rule in every command (README, "pavtrainer"):
//   --record PATH  what the command flies, recorded: the session of fly and experiment, replay's re-flight,
//                  and (a folder) every flight of the safety suite;
//   --out PATH     the main output of a command that flies nothing into it itself: a folder (batch, plot,
//                  report) or a file (field's result, recover's session); the older spelling --output of
//                  field and recover is an alias for one round;
//   --csv, --json, --png, --plot, --video, --mcap, --slurm  a further output, named by its format.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trainer/study/safety_run.hpp"
#include "trainer/view/video.hpp"

namespace pav::cli {

/// What --set KEY=VALUE changes where it is given.
enum class SetScope {
  kFlight,  // fly: the scenario before flying; the pilot flies the change (closed loop)
  kReplay,  // replay: the scenario the recorded stick is replayed against (open loop)
  kSuite,   // safety, batch --suite safety: every encounter's scenario
};
CLI::Option* addSetOption(CLI::App& app, std::vector<std::string>& sets, SetScope scope);

/// --seed N, kept as text for study::parseUnsigned (CLI11 would clamp "-1" to 2^64-1); what: what it seeds.
CLI::Option* addSeedOption(CLI::App& app, std::string& seed, const std::string& what);

/// --record PATH: what the command flies, recorded (the rule above).
CLI::Option* addRecordOption(CLI::App& app, std::string& path, const std::string& help);
/// --out PATH (and old_spelling, an alias for one round, when given): the main output (the rule above).
CLI::Option* addOutOption(CLI::App& app, std::string& path, const std::string& help,
                          const char* old_spelling = nullptr);

/// --duration S and --sensor TYPE: the scenario's own overridden (applyDuration, applySensor). Returns their
/// group, "Scenario" (a command adds its other choices of the scenario to it).
CLI::Option_group* addScenarioChoices(CLI::App& app, std::optional<double>& duration, std::string& sensor);

/// --video FILE.mp4, --video-fps, --video-size, --video-view: the flight rendered headless.
struct VideoArgs {
  std::string path;
  double fps = 30.0;
  std::string size = "1280x720";
  std::string view = "chase";
};
/// what: the flight the video shows ("the flight", "the re-flight").
void addVideoOptions(CLI::App& app, VideoArgs& video, const std::string& what);
/// The video's options, checked before anything flies (exit 2); none without --video.
std::optional<trainer::VideoOptions> videoOptions(const VideoArgs& video);

/// --view, --view-size, --results-wait, --results-screenshot: the live window.
struct WindowArgs {
  bool view = false;
  std::string size = "960x540";
  std::optional<double> results_wait_s;  // default: the results screen waits for a key
  std::string results_screenshot;
};
/// view: what --view shows. Returns the group (a command adds its own window options to it).
CLI::Option_group* addWindowOptions(CLI::App& app, WindowArgs& window, const std::string& view);
/// The window's size, checked with the display before anything is read or flown: a bad size, or no display to
/// open the window on, is exit 2.
std::pair<int, int> checkWindow(const WindowArgs& window);

/// The safety suite's options (--count, --seed, --mode, --pilot, --participants, --ablation, --set), each
/// help text led by prefix ("--suite safety: " in batch). The mode's default is o.mode as given.
void addSuiteOptions(CLI::App& app, study::SuiteOptions& o, const std::string& prefix);

}  // namespace pav::cli

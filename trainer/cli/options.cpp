#include "trainer/cli/options.hpp"

#include <unistd.h>

#include <tuple>

#include "recordings/scenario/config_error.hpp"
#include "trainer/view/live_view.hpp"

namespace pav::cli {
namespace {

using recordings::ConfigError;

trainer::ViewMode parseViewMode(const std::string& text, const char* option) {
  if (text == "chase") return trainer::ViewMode::kChase;
  if (text == "first-person" || text == "fpv") return trainer::ViewMode::kFirstPerson;
  if (text == "top-down" || text == "top") return trainer::ViewMode::kTopDown;
  throw ConfigError("(command line)", option, text, "must be chase, first-person or top-down");
}

}  // namespace

CLI::Option* addSetOption(CLI::App& app, std::vector<std::string>& sets, SetScope scope) {
  const char* what = "";
  switch (scope) {
    case SetScope::kFlight:
      what = "closed-loop what-if: change a scenario parameter before flying, e.g. field.mu=40";
      break;
    case SetScope::kReplay:
      what =
          "open-loop what-if: the recorded stick against a changed parameter, e.g. field.mu=30 (closed loop: "
          "fly --set)";
      break;
    case SetScope::kSuite:
      what = "a scenario override for every encounter, e.g. assist.standoff_m=0.8";
      break;
  }
  return app.add_option("--set", sets, std::string(what) + "; KEY=VALUE, repeatable");
}

CLI::Option* addSeedOption(CLI::App& app, std::string& seed, const std::string& what) {
  return app.add_option("--seed", seed, what);
}

CLI::Option* addRecordOption(CLI::App& app, std::string& path, const std::string& help) {
  return app.add_option("--record", path, help);
}

CLI::Option* addOutOption(CLI::App& app, std::string& path, const std::string& help,
                          const char* old_spelling) {
  if (!old_spelling) return app.add_option("--out", path, help);
  return app.add_option(std::string("--out,") + old_spelling, path,
                        help + " (" + old_spelling + ": its older name, kept for one round)");
}

CLI::Option_group* addScenarioChoices(CLI::App& app, std::optional<double>& duration, std::string& sensor) {
  auto* g = app.add_option_group("Scenario", "what is flown, changed from the scenario file's");
  g->add_option("--duration", duration, "simulated seconds (overrides the scenario)");
  g->add_option("--sensor", sensor, "stereo | depth | points (overrides the scenario's sensor.type)");
  return g;
}

void addVideoOptions(CLI::App& app, VideoArgs& v, const std::string& what) {
  auto* g = app.add_option_group("Video", what + " rendered headless into an MP4 (docs/view.md)");
  g->add_option("--video", v.path, "render " + what + " as an H.264 MP4 (the live view and HUD, headless)");
  g->add_option("--video-fps", v.fps, "the video's frames per simulated second (default 30)");
  g->add_option("--video-size", v.size, "the video's size, WIDTHxHEIGHT, both even (default 1280x720)");
  g->add_option("--video-view", v.view, "chase (default) | first-person | top-down");
}

std::optional<trainer::VideoOptions> videoOptions(const VideoArgs& args) {
  if (args.path.empty()) return std::nullopt;
  trainer::VideoOptions v;
  v.path = args.path;
  v.fps = args.fps;
  std::tie(v.width, v.height) = trainer::parseVideoSize(args.size);
  v.mode = parseViewMode(args.view, "--video-view");
  v.progress = ::isatty(2) != 0;
  trainer::checkVideoOptions(v);
  return v;
}

CLI::Option_group* addWindowOptions(CLI::App& app, WindowArgs& w, const std::string& view) {
  auto* g = app.add_option_group("Window", "the live window (needs a display; docs/view.md)");
  g->add_flag("--view", w.view, view);
  g->add_option("--view-size", w.size, "the window's size, WIDTHxHEIGHT (even; default 960x540)");
  g->add_option("--results-wait", w.results_wait_s,
                "with --view: the results screen closes after S seconds (default: it waits for a key)");
  g->add_option("--results-screenshot", w.results_screenshot, "with --view: the results screen as a PNG");
  return g;
}

std::pair<int, int> checkWindow(const WindowArgs& w) {
  const auto size = trainer::parseVideoSize(w.size, "--view-size");
  if (!trainer::displayAvailable()) {
    throw ConfigError("(command line)", "--view", "",
                      "needs a display to open its window on: DISPLAY is not set (run it on the desktop, or "
                      "under xvfb-run; headless runs need no --view)");
  }
  return size;
}

void addSuiteOptions(CLI::App& app, study::SuiteOptions& o, const std::string& prefix) {
  auto* g =
      app.add_option_group("Safety suite", "the suite's encounters, conditions and pilots (docs/safety.md)");
  g->add_option("--count", o.count, prefix + "encounters (default 1000)");
  addSeedOption(*g, o.seed, prefix + "the suite's seed (default 1)");
  g->add_option(
      "--mode", o.mode,
      prefix +
          "paper | improved | filter | both (paper, improved) | all (the three): the assist(s) flown "
          "beside 'off' (default " +
          o.mode + ")");
  g->add_option(
      "--pilot", o.pilot,
      prefix + "careless (default) | participants | both: who flies (participants: the operator model)");
  g->add_option("--participants", o.participants,
                prefix + "operator script whose participants fly (default operators-airway)");
  g->add_flag("--ablation", o.ablation, prefix + "also the improved mode with each change alone");
  auto* set = addSetOption(*g, o.sets, SetScope::kSuite);
  set->description(prefix + set->get_description());
}

}  // namespace pav::cli

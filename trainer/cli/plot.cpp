// pavtrainer plot: every figure of a recorded session into a folder (trajectory from above and the side,
// forces and inputs, pilot/assist/total commands with the events), with the plotting code of fly --plot; two
// sessions or more: the overlay figures, each session labelled by what differs between their headers.
#include <cstdio>
#include <filesystem>

#include "recordings/analysis/session_read.hpp"
#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/render/charts/flight_plot.hpp"
#include "trainer/render/charts/overlay_plot.hpp"

namespace pav::cli {
namespace {

int plot(const std::vector<std::string>& sessions, const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw recordings::ConfigError("(command line)", "--out", out, "is a file, not a folder");
  }
  const bool overlay = sessions.size() > 1;
  const std::vector<std::string> names =
      overlay ? std::vector<std::string>{"overlay-flight.png", "overlay-trajectory-top.png",
                                         "overlay-trajectory-side.png"}
              : std::vector<std::string>{"trajectory-top.png", "trajectory-side.png", "flight.png",
                                         "commands.png"};
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const auto& s : sessions) inputs.emplace_back("session", s);
  for (const auto& s : sessions) recordings::checkInputFile("session", s);
  // The folder is made (as report --out does) before the outputs' checks, which want it to exist.
  fs::create_directories(out, ec);
  if (ec) throw recordings::ConfigError("(command line)", "--out", out, "cannot be created: " + ec.message());
  std::vector<recordings::OutputFile> outputs;
  for (const auto& n : names)
    outputs.push_back({"--out", (fs::path(out) / n).string(), recordings::OutputKind::kDerived});
  checkFiles(inputs, outputs);
  std::vector<recordings::Session> loaded;
  for (const auto& path : sessions) {
    loaded.push_back(recordings::readSession(path));
    if (loaded.back().frames.empty()) {
      std::fprintf(stderr, "pavtrainer: warning: %s has no frames: the figures are empty\n", path.c_str());
    }
  }
  if (!overlay) {
    for (const auto& f : trainer::writeSessionFigures(loaded.front(), out))
      std::printf("figure       %s\n", f.c_str());
    return 0;
  }
  const auto labels = trainer::sessionLabels(loaded);
  for (std::size_t k = 0; k < sessions.size(); ++k)
    std::printf("session      %s: %s\n", sessions[k].c_str(), labels[k].c_str());
  for (const auto& f : trainer::writeOverlayFigures(loaded, labels, out))
    std::printf("figure       %s\n", f.c_str());
  return 0;
}

}  // namespace

Command addPlotCommand(CLI::App& app) {
  auto sessions = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "plot", "every figure of a session (trajectory, forces, commands, events); of several, the overlay");
  c->add_option("sessions", *sessions, "session JSON files (two or more: overlaid on shared axes)")
      ->required();
  addOutOption(*c, *out, "folder to write the PNGs into (made if missing; the PNGs replaced)")->required();
  return {c, [sessions, out] { return plot(*sessions, *out); }};
}

}  // namespace pav::cli

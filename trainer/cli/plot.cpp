// pavtrainer plot: every figure of a recorded session into a folder (trajectory from above and the side,
// forces and inputs, pilot/assist/total commands with the events), with the plotting code of fly --plot.
#include <cstdio>
#include <filesystem>

#include "recordings/config_error.hpp"
#include "recordings/session_io.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/render/flight_plot.hpp"

namespace pav::cli {
namespace {

int plot(const std::string& session, const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) {
    throw recordings::ConfigError("(command line)", "--out", out, "must be an existing folder");
  }
  const std::vector<std::string> names = {"trajectory-top.png", "trajectory-side.png", "flight.png",
                                          "commands.png"};
  std::vector<recordings::OutputFile> outputs;
  for (const auto& n : names)
    outputs.push_back({"--out", (fs::path(out) / n).string(), recordings::OutputKind::kDerived});
  checkFiles({{"session", session}}, outputs);
  const auto s = recordings::readSession(session);
  if (s.frames.empty()) {
    std::fprintf(stderr, "pavtrainer: warning: %s has no frames: the figures are empty\n", session.c_str());
  }
  for (const auto& f : trainer::writeSessionFigures(s, out)) std::printf("figure       %s\n", f.c_str());
  return 0;
}

}  // namespace

Command addPlotCommand(CLI::App& app) {
  auto session = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* c = app.add_subcommand("plot", "every figure of a session: trajectory, forces, commands, events");
  c->add_option("session", *session, "session JSON")->required();
  c->add_option("--out", *out, "folder to write the PNGs into (replaced)")->required();
  return {c, [session, out] { return plot(*session, *out); }};
}

}  // namespace pav::cli

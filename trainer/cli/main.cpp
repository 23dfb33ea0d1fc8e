// pavtrainer: the command-line front end, one file per subcommand. Exit status: 0 ok, 2 bad input (a message
// names the file, field and value), 1 anything else.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "recordings/scenario/config_error.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/version/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "PAV Trainer: operator-in-the-loop flight trainer with dynamic potential field collision avoidance"};
  app.set_version_flag("--version", std::string(pav::trainer::kVersion) + " (" + pav::trainer::kCommit + ")");
  app.require_subcommand(1);
  const std::vector<pav::cli::Command> commands{
      pav::cli::addFlyCommand(app),        pav::cli::addDevicesCommand(app),
      pav::cli::addReplayCommand(app),     pav::cli::addRecoverCommand(app),
      pav::cli::addAnalyzeCommand(app),    pav::cli::addExportCommand(app),
      pav::cli::addExperimentCommand(app), pav::cli::addFieldCommand(app),
      pav::cli::addPlotCommand(app),       pav::cli::addHapticsCommand(app),
      pav::cli::addSafetyCommand(app),     pav::cli::addViewCommand(app),
      pav::cli::addScenariosCommand(app),  pav::cli::addBatchCommand(app),
      pav::cli::addSweepCommand(app),      pav::cli::addReportCommand(app),
      pav::cli::addLessonsCommand(app),    pav::cli::addProgressCommand(app),
  };
  // CLI11 reads an unknown first word as a stray argument and says only "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const auto& c : commands) {
      known = known || c.app->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "pavtrainer: (command line): command = %s: unknown command (one of %s)\n",
                   std::string(argv[1]).substr(0, 40).c_str(), names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const auto& c : commands) {
      if (*c.app) return c.run();
    }
  } catch (const pav::recordings::ConfigError& e) {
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

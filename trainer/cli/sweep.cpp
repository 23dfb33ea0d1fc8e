// pavtrainer sweep: a grid of what-ifs flown and overlaid (docs/sweep.md). The options, and each cell's
// flight as fly's own command line (runFlyCommandLine); the grid, the pool and the table are
// trainer/study/sweep.hpp's.
#include "trainer/study/sweep.hpp"

#include <memory>

#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"

namespace pav::cli {

Command addSweepCommand(CLI::App& app) {
  auto o = std::make_shared<study::SweepRequest>();
  auto* c = app.add_subcommand(
      "sweep", "fly a grid of what-ifs (--set KEY=V1,V2,...) and overlay them, with a table of the metrics");
  c->add_option("--scenario", o->scenario, "scenario JSON, or a built-in name (paper-headon, ...)");
  auto* set = addSetOption(*c, o->sets, SetScope::kFlight);
  set->description(
      "an axis of the grid: KEY=V1,V2,... (e.g. field.mu=10,20,40), each value flown as fly --set KEY=V; "
      "repeatable: the cartesian product is flown");
  c->add_option("--jobs", o->jobs, "cells flown at once, each in its own process (default 1)");
  addSeedOption(*c, o->seed, "seed for the world's random points in every cell (overrides the scenario)");
  c->add_option("--duration", o->duration_s, "simulated seconds of every cell (overrides the scenario)");
  addOutOption(
      *c, o->out,
      "folder for the cells' sessions, the overlay PNGs, sweep.csv and sweep.json (made if missing)");
  c->add_flag("--overwrite", o->overwrite, "replace the sessions an earlier sweep left in the folder");
  return {c, [o] {
            return study::runSweep(*o,
                                   [](const std::vector<std::string>& args, recordings::Summary* summary) {
                                     return runFlyCommandLine(args, summary);
                                   });
          }};
}

}  // namespace pav::cli

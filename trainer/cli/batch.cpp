// pavtrainer batch: a study's cells (docs/studies.md). The options, and the cell's flight as fly's own
// command line (runFlyCommandLine); the orchestration is trainer/study/batch.hpp's.
#include "trainer/study/batch.hpp"

#include <memory>

#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"

namespace pav::cli {
namespace {

void addSlurmOptions(CLI::App& c, study::BatchRequest& o) {
  auto* g = c.add_option_group("Slurm", "--slurm: the array's resources and layout (docs/studies.md)");
  g->add_option("--time", o.slurm_options.time, "--slurm: #SBATCH --time (e.g. 0:30:00)");
  g->add_option("--mem", o.slurm_options.mem, "--slurm: #SBATCH --mem (e.g. 2G)");
  g->add_option("--partition", o.slurm_options.partition, "--slurm: #SBATCH --partition");
  g->add_option("--account", o.slurm_options.account, "--slurm: #SBATCH --account");
  g->add_option("--cells-per-task", o.slurm_options.cells_per_task,
                "--slurm: cells run by each array task (1)");
  g->add_option("--max-array-size", o.slurm_options.max_array_size,
                "--slurm: the cluster's MaxArraySize (1001): more cells per task when needed to fit");
  g->add_option("--array-throttle", o.slurm_options.throttle, "--slurm: at most N array tasks at once (%N)");
  g->add_option("--data", o.slurm_options.data,
                "--slurm: the data folder the tasks read (PAVTRAINER_DATA; default: this binary's)");
}

}  // namespace

Command addBatchCommand(CLI::App& app) {
  auto o = std::make_shared<study::BatchRequest>();
  auto* c =
      app.add_subcommand("batch", "a study's cells: one (--index), all here (--jobs), or an sbatch array");
  c->add_option("experiment", o->experiment,
                "experiment file (docs/studies.md), or a built-in name (assets/studies)");
  addOutOption(*c, o->out, "the results folder (made if absent; another experiment's is refused)");
  c->add_option("--index", o->index,
                "run exactly this cell (default: SLURM_ARRAY_TASK_ID, else JOB_COMPLETION_INDEX)");
  c->add_option("--jobs", o->jobs, "run every cell here, N processes at a time");
  c->add_flag("--print-count", o->print_count, "print the number of cells and exit");
  c->add_flag(
      "--plain", o->plain,
      "write the cells' sessions as plain JSON (sessions/cell-NNNNNN.json; default: zstd, .json.zst)");
  c->add_flag("--print-command", o->print_command,
              "with --index: print the cell's fly command line and exit");
  c->add_option("--slurm", o->slurm, "write an sbatch array script (default DIR/batch.sbatch)")
      ->expected(0, 1)
      ->each([o](const std::string&) { o->slurm_given = true; });
  addSlurmOptions(*c, *o);
  c->add_option("--suite", o->suite, "safety: the safety suite's encounters x conditions as cells");
  addSuiteOptions(*c, o->suite_options, "--suite safety: ");
  auto pilot = std::make_shared<std::string>();
  c->add_option(
       "--pilot-run", *pilot,
       "run the cells of the first N participants (default 2; every condition, first task and seed), "
       "then warn about metrics that do not vary")
      ->expected(0, 1);
  return {c, [o, c, pilot] {
            study::BatchRequest request = *o;
            request.slurm_given = request.slurm_given || c->count("--slurm") > 0;
            if (c->count("--pilot-run") > 0)
              request.pilot_run =
                  pilot->empty() ? std::size_t{2} : study::parseUnsigned("--pilot-run", *pilot);
            return study::runBatch(request,
                                   [](const std::vector<std::string>& args, recordings::Summary* summary) {
                                     return runFlyCommandLine(args, summary);
                                   });
          }};
}

}  // namespace pav::cli

// pavtrainer safety: the safety suite (trainer/safety/, docs/safety.md). The options; the run, --jobs workers
// included, is trainer/study/safety_run.hpp's.
#include <memory>

#include "trainer/cli/common.hpp"
#include "trainer/cli/options.hpp"
#include "trainer/study/safety_run.hpp"

namespace pav::cli {

Command addSafetyCommand(CLI::App& app) {
  auto o = std::make_shared<study::SafetyRunOptions>();
  o->suite.mode = "all";
  auto* c =
      app.add_subcommand("safety", "the safety suite: seeded encounters, careless pilot, assist off vs on");
  addSuiteOptions(*c, o->suite, "");
  c->add_option("--jobs", o->jobs, "worker processes (the result does not depend on it)");
  c->add_option("--csv", o->csv, "per family and condition, as CSV");
  c->add_option("--json", o->json, "the statistics and every flight's numbers, as JSON");
  addRecordOption(*c, o->record, "an existing folder: every flight's session, NAME-CONDITION.json");
  c->add_flag("--compress", o->compress, "--record: the sessions zstd-compressed, NAME-CONDITION.json.zst");
  c->add_flag("--overwrite", o->overwrite,
              "--record: replace the sessions an earlier run left in the folder");
  c->add_option("--worker", o->worker, "run only encounters FIRST:COUNT, print their result lines")
      ->group("");
  return {c, [o] { return study::runSafety(*o); }};
}

}  // namespace pav::cli

// The sbatch script's text (trainer/study/slurm.hpp), no binary and no cluster: its #SBATCH lines, the cells
// each array task runs, the paths quoted for sbatch and for bash, values sbatch would misread refused.
#include "trainer/study/slurm.hpp"

#include <catch2/catch.hpp>

#include "recordings/scenario/config_error.hpp"

namespace {
using pav::study::SlurmJob;
using pav::study::SlurmOptions;

SlurmJob job(std::size_t cells, const std::string& out = "/scratch/study") {
  return {
      "tiny", "27061cc320c76d8f", cells, "batch '/data/tiny.json' --out '" + out + "'", out + "/batch.sbatch",
      out};
}

}  // namespace

TEST_CASE("slurm: the script's resources, array, logs and the task's loop over its cells", "[unit]") {
  const SlurmOptions so{.time = "0:30:00",
                        .mem = "2G",
                        .partition = "short",
                        .account = "lab-1",
                        .data = "",
                        .cells_per_task = 3,
                        .max_array_size = 1001,
                        .throttle = 2};
  const auto text =
      pav::study::slurmScript(so, job(4), "/opt/pav/bin/pavtrainer", "/opt/pav/share/pavtrainer");
  CHECK(text.rfind(
            "#!/bin/bash\n# pavtrainer batch: tiny (27061cc320c76d8f), 4 cells, 3 per array task, 2 tasks",
            0) == 0);
  CHECK_THAT(text, Catch::Contains("\n#SBATCH --job-name=pav-tiny\n#SBATCH --array=0-1%2\n"));
  CHECK_THAT(text, Catch::Contains("#SBATCH --time=0:30:00\n#SBATCH --mem=2G\n#SBATCH --partition=short\n"
                                   "#SBATCH --account=lab-1\n"));
  CHECK_THAT(text, Catch::Contains("#SBATCH --output=\"/scratch/study/logs/task-%A_%a.out\"\n"
                                   "#SBATCH --error=\"/scratch/study/logs/task-%A_%a.err\"\n"));
  CHECK_THAT(text, Catch::Contains("export PAVTRAINER_DATA='/opt/pav/share/pavtrainer'\n"
                                   "PAVTRAINER='/opt/pav/bin/pavtrainer'\n"));
  CHECK_THAT(text, Catch::Contains("first=$(( SLURM_ARRAY_TASK_ID * 3 ))\nlast=$(( first + 2 ))\n"
                                   "if (( last > 3 )); then last=3; fi\n"));
  CHECK_THAT(text, Catch::EndsWith(
                       "\"$PAVTRAINER\" batch '/data/tiny.json' --out '/scratch/study' --index \"$i\" || "
                       "rc=$?\ndone\nexit $rc\n"));
}

TEST_CASE("slurm: cells per task raised to fit MaxArraySize, a folder with a space and a % quoted",
          "[unit]") {
  SlurmOptions so;
  CHECK(pav::study::cellsPerTask(so, 1001) == 1);
  CHECK(pav::study::cellsPerTask(so, 3000) == 3);  // 1000 tasks
  so.max_array_size = 10;
  CHECK(pav::study::cellsPerTask(so, 101) == 11);
  const auto text =
      pav::study::slurmScript(SlurmOptions{}, job(3000, "/scratch/a b%"), "/bin/pavtrainer", "/d");
  CHECK_THAT(text, Catch::Contains("#SBATCH --array=0-999\n"));
  CHECK_THAT(text, Catch::Contains("#SBATCH --output=\"/scratch/a b%%/logs/task-%A_%a.out\"\n"));
  CHECK_THAT(text, Catch::Contains("Submit: sbatch '/scratch/a b%/batch.sbatch'\n"));
}

TEST_CASE("slurm: a value sbatch would misread, a path with a newline, a zero count: refused", "[unit]") {
  using pav::recordings::ConfigError;
  SlurmOptions bad_time, no_cells, no_throttle;
  bad_time.time = "1:00;touch x";
  CHECK_THROWS_AS(pav::study::checkSlurmOptions(bad_time), ConfigError);
  no_cells.cells_per_task = 0;
  CHECK_THROWS_AS(pav::study::checkSlurmOptions(no_cells), ConfigError);
  no_throttle.throttle = 0;
  CHECK_THROWS_AS(pav::study::checkSlurmOptions(no_throttle), ConfigError);
  CHECK_THROWS_AS(pav::study::checkSlurmJob(SlurmOptions{}, job(4, "/scratch/a\nb"), true, {}), ConfigError);
}

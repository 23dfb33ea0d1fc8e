// analyze DIR --model end to end: a study flown by batch, its mixed model written and fitted by Rscript
// (lme4; the test fails where R is missing), the estimates read back and printed.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "recordings/analysis/mixed_model.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::stringstream text;
  text << std::ifstream(p).rdbuf();
  return text.str();
}

int run(const std::string& args, const fs::path& out) {
  const int rc =
      std::system((std::string(PAV_TRAINER_EXE) + " " + args + " >'" + out.string() + "' 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST_CASE("analyze DIR --model: the study's mixed model written beside its long CSV and fitted by lme4",
          "[functional]") {
  const fs::path d = fs::temp_directory_path() / ("pav_analyze_model." + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path study = d / "tiny";
  REQUIRE(run("batch " PAV_SOURCE_DIR "/assets/studies/tiny.json --out '" + study.string() + "' --jobs 2",
              d / "batch.txt") == 0);
  REQUIRE(run("analyze '" + study.string() + "' --model", d / "analyze.txt") == 0);
  const std::string printed = slurp(d / "analyze.txt");
  INFO(printed);
  CHECK_THAT(printed, Catch::Contains("mixed model (lme4, ML)"));
  CHECK(fs::is_regular_file(study / "model" / "long.csv"));
  CHECK(fs::is_regular_file(study / "model" / "model.R"));
  CHECK(fs::is_regular_file(study / "model" / "model.txt"));
  const auto rows = pav::recordings::readMixedModelCsv((study / "model" / "model.csv").string());
  REQUIRE_FALSE(rows.empty());
  bool fitted = false;
  for (const auto& r : rows) {
    // Two participants, one session each per condition: fitted with a random intercept, or not fitted
    // with the reason said (a metric without variance).
    CHECK((r.random == "intercept" || (r.term.empty() && !r.note.empty())));
    if (r.term == "conditionassist-on") {
      fitted = true;
      CHECK(r.n_participants == 2);
      CHECK(r.n_obs == 4);
    }
  }
  CHECK(fitted);
  fs::remove_all(d);
}

// pavtrainer sweep against an independent oracle: the four cells of a 2 x 2 grid flown one by one with
// `pavtrainer fly --set`, each session read by the analysis pass; the sweep's table (sweep.json, sweep.csv)
// must hold exactly their metrics, its overlay figures must be written, and bad values must be exit 2 with
// nothing written.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_analysis.hpp"
#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using pav::test::slurp;

fs::path dir() {
  return pav::test::processFolder("pav_sweep_test");
}

pav::test::CliRun run(const std::string& args) {
  return pav::test::runCli(dir(), args);
}

const std::string kHeadon = PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json";

}  // namespace

TEST_CASE("sweep: a 2 x 2 grid's table equals the four cells flown by fly --set one by one", "[functional]") {
  const fs::path out = dir() / "grid";
  fs::remove_all(out);
  const auto r = run("sweep --scenario " + kHeadon +
                     " --set field.mu=10,40 --set assist.mode=paper,improved --duration 8 --jobs 2 --out " +
                     out.string());
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto table = nlohmann::json::parse(slurp(out / "sweep.json"));
  REQUIRE(table["cells"].size() == 4);
  // The grid, first axis slowest, flown here as four separate fly commands.
  const std::vector<std::pair<std::string, std::string>> grid = {
      {"10", "paper"}, {"10", "improved"}, {"40", "paper"}, {"40", "improved"}};
  std::size_t compared = 0;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const auto& cell = table["cells"][k];
    CHECK(cell["set"]["field.mu"] == grid[k].first);
    CHECK(cell["set"]["assist.mode"] == grid[k].second);
    CHECK(cell["label"] == "field.mu=" + grid[k].first + ", assist.mode=" + grid[k].second);
    const std::string one = (dir() / ("one-" + std::to_string(k) + ".json")).string();
    fs::remove(one);
    const auto f = run("fly --scenario " + kHeadon + " --set field.mu=" + grid[k].first +
                       " --set assist.mode=" + grid[k].second + " --duration 8 --record " + one);
    REQUIRE(f.status == 0);
    const auto oracle = pav::recordings::analyzeSessionFile(one);
    CHECK(cell["outcome"] == oracle.summary.outcome);
    for (std::size_t c = 0; c < pav::recordings::analysisColumnCount(); ++c) {
      const auto expected = pav::recordings::analysisColumnValue(c, oracle.a);
      const auto& got = cell["metrics"][pav::recordings::analysisColumnName(c)];
      INFO("cell " << k + 1 << ", " << pav::recordings::analysisColumnName(c));
      if (!expected) {
        CHECK(got.is_null());
        continue;
      }
      REQUIRE(got.is_number());
      CHECK(got.get<double>() == *expected);  // the same flight: the same bits
      ++compared;
    }
    // The sweep's own session of the cell is the one fly records (its frames, tick for tick).
    CHECK(slurp(cell["session"].get<std::string>()).size() == slurp(one).size());
  }
  CHECK(compared >= 4 * 8);
  // The cells differ (the grid is not four copies of one flight).
  CHECK(table["cells"][0]["metrics"]["min_separation"] != table["cells"][2]["metrics"]["min_separation"]);
  // The CSV: a header and a row per cell; the text table on standard output.
  std::istringstream csv(slurp(out / "sweep.csv"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  REQUIRE(lines.size() == 5);
  CHECK(lines[0].rfind("cell,label,session,field.mu,assist.mode,status,outcome,", 0) == 0);
  CHECK(r.out.find("#4  field.mu=40, assist.mode=improved") != std::string::npos);
  // The overlay, one figure per view, each a PNG.
  for (const char* png : {"overlay-flight.png", "overlay-trajectory-top.png", "overlay-trajectory-side.png"})
    CHECK(slurp(out / png).substr(1, 3) == "PNG");
}

TEST_CASE("sweep: bad values are exit 2 naming option and value, nothing written", "[functional]") {
  const fs::path out = dir() / "refused";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set field.bogus=1,2", "field.bogus"},          // an unknown key
      {"--set field.mu=", "field.mu="},                  // an empty list
      {"--set field.mu=10,,20", "field.mu=10,,20"},      // an empty value in it
      {"--set field.mu=10,ten", "ten"},                  // not a number where one is wanted
      {"--set field.mu=10 --set field.mu=20", "--set"},  // one key twice
      {"--set field.mu=10,20 --jobs 0", "--jobs"},
      {"--set field.mu=10,20 --jobs -1", "--jobs"},
      {"--set field.mu=10,20 --seed x", "--seed"},
      {"", "--set"},  // nothing to sweep
  };
  for (const auto& [args, named] : cases) {
    fs::remove_all(out);
    const auto r = run("sweep --scenario " + kHeadon + " " + args + " --out " + out.string());
    INFO(args << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(named) != std::string::npos);
    CHECK(!fs::exists(out));
  }
  fs::remove_all(out);
  const auto r = run("sweep --scenario no-such-scenario --set field.mu=10 --out " + out.string());
  CHECK(r.status == 2);
  CHECK(r.err.find("no-such-scenario") != std::string::npos);
  CHECK(!fs::exists(out));
}

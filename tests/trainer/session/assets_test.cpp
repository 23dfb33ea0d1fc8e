// The data lookup over made-up folders: which place wins, names against paths, what an unknown name says.
#include "trainer/session/assets.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "recordings/scenario/config_error.hpp"

namespace {

namespace fs = std::filesystem;
using pav::trainer::DataSearch;
using pav::trainer::findDataDir;
using pav::trainer::resolveDataFile;

// A data folder with the given scenarios (empty files: the lookup never reads them).
fs::path dataFolder(const std::string& name, std::initializer_list<const char*> scenarios) {
  const fs::path dir = fs::temp_directory_path() / ("pav_assets_test_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir / "scenarios");
  for (const char* s : scenarios) std::ofstream(dir / "scenarios" / s) << "{}";
  return dir;
}

}  // namespace

TEST_CASE("the data folder: PAVTRAINER_DATA, then the install, then the source tree", "[functional]") {
  const auto env = dataFolder("env", {"a.json"});
  const auto installed = dataFolder("installed", {"b.json"});
  const auto source = dataFolder("source", {"c.json"});
  const fs::path nothing = fs::temp_directory_path() / "pav_assets_test_no_such_folder";

  CHECK(findDataDir({env.string(), installed, source})->origin == "PAVTRAINER_DATA");
  CHECK(findDataDir({std::nullopt, installed, source})->path == installed);
  CHECK(findDataDir({std::string(), installed, source})->origin == "installed");  // set but empty: unset
  CHECK(findDataDir({std::nullopt, nothing, source})->origin == "source tree");
  CHECK_FALSE(findDataDir({std::nullopt, nothing, nothing}).has_value());
  // A build folder's ../share/pavtrainer is no data folder; only one with scenarios/ counts.
  CHECK(findDataDir({std::nullopt, installed.parent_path(), source})->origin == "source tree");
  // A PAVTRAINER_DATA that holds no data is an error, never passed over for the next place.
  CHECK_THROWS_WITH(findDataDir({nothing.string(), installed, source}),
                    Catch::Contains("PAVTRAINER_DATA = " + nothing.string()));
  fs::remove_all(env.parent_path());
}

TEST_CASE("a scenario argument: a path as given, a bare name from the data folder", "[functional]") {
  const auto dir = dataFolder("names", {"paper-headon.json", "experiment-up-down.json"});
  const pav::trainer::DataDir data{dir, "test"};
  const std::string builtin = (dir / "scenarios" / "paper-headon.json").string();
  CHECK(resolveDataFile("--scenario", "paper-headon", "scenarios", data) == builtin);
  CHECK(resolveDataFile("--scenario", "paper-headon.json", "scenarios", data) == builtin);
  CHECK(resolveDataFile("--scenario", builtin, "scenarios", data) == builtin);
  // Anything with a folder in it is a path, existing or not: the loader names it if it is missing.
  CHECK(resolveDataFile("--scenario", "/nonexistent.json", "scenarios", data) == "/nonexistent.json");
  CHECK(resolveDataFile("--scenario", "sub/x.json", "scenarios", data) == "sub/x.json");
  CHECK(pav::trainer::builtinNames(data, "scenarios") ==
        std::vector<std::string>{"experiment-up-down", "paper-headon"});
  CHECK_THROWS_AS(resolveDataFile("--scenario", "paper-tailon", "scenarios", data),
                  pav::recordings::ConfigError);
  CHECK_THROWS_WITH(
      resolveDataFile("--scenario", "paper-tailon", "scenarios", data),
      Catch::Contains("--scenario = paper-tailon") && Catch::Contains("experiment-up-down, paper-headon"));
  fs::remove_all(dir.parent_path());
}

TEST_CASE("this build finds the source tree's data and its mapping database", "[functional]") {
  const auto data = findDataDir(pav::trainer::defaultDataSearch());
  REQUIRE(data.has_value());
  if (data->origin == "source tree") {  // PAVTRAINER_DATA may point elsewhere on a developer's machine
    CHECK(fs::equivalent(data->path, PAV_SOURCE_DIR "/assets"));
    CHECK(fs::equivalent(pav::trainer::defaultMappingDb(),
                         PAV_SOURCE_DIR "/assets/input/gamecontrollerdb.txt"));
  }
  CHECK(fs::is_regular_file(resolveDataFile("--scenario", "paper-headon", "scenarios")));
}

TEST_CASE("the old pilot name route-autopilot resolves to the airway autopilot's file", "[functional]") {
  const auto airway = resolveDataFile("--pilot script", "airway-autopilot", "pilots");
  REQUIRE(fs::is_regular_file(airway));
  CHECK(fs::path(airway).filename() == "airway-autopilot.json");
  CHECK(resolveDataFile("--pilot script", "route-autopilot", "pilots") == airway);
  CHECK(resolveDataFile("--pilot script", "route-autopilot.json", "pilots") == airway);
  // An alias, not a copy: no file of the old name ships, and the alias holds only for pilots.
  CHECK_FALSE(fs::exists(fs::path(PAV_SOURCE_DIR "/assets/pilots/route-autopilot.json")));
  CHECK_THROWS_AS(resolveDataFile("--scenario", "route-autopilot", "scenarios"),
                  pav::recordings::ConfigError);
}

// Where pavtrainer finds its data (scenarios/, pilots/, input/, schema/): an
// installed trainer has no source tree, a developer's build has no install.
// Names on the command line (`--scenario paper-headon`) resolve here.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pav::trainer {

/// The places the data folder may be, in the order they are tried.
struct DataSearch {
  std::optional<std::string> env;       // $PAVTRAINER_DATA, if set
  std::filesystem::path installed;      // <dir of the executable>/../share/pavtrainer (empty: skip)
  std::filesystem::path source_assets;  // the source tree's assets/, compiled in (empty: skip)
};

/// The data folder found and which of the places it was.
struct DataDir {
  std::filesystem::path path;
  std::string origin;  // "PAVTRAINER_DATA", "installed" or "source tree"
};

/// The search of this process: the environment, the running executable's location, the compiled-in tree.
DataSearch defaultDataSearch();

/// The first place that holds a scenarios/ folder; nullopt if none does. A set, non-empty PAVTRAINER_DATA
/// must hold one (it is never passed over silently): throws recordings::ConfigError naming the variable.
std::optional<DataDir> findDataDir(const DataSearch& search);
/// findDataDir(defaultDataSearch()), looked up once per process; throws recordings::ConfigError naming
/// every place tried when none has data.
const DataDir& dataDir();

/// The built-in names of a data subfolder ("scenarios", "pilots"): its *.json files without the suffix,
/// sorted.
std::vector<std::string> builtinNames(const DataDir& data, const std::string& subfolder);

/// A file argument that may be a built-in name: an existing file is returned as given; a bare name (no '/')
/// is looked up as <data>/<subfolder>/NAME(.json) (an old name kept as an alias, the pilot `route-autopilot`,
/// as the file now holding it: `airway-autopilot`); anything else is returned as given, for the loader to
/// report. An unknown bare name throws recordings::ConfigError naming the option and listing the built-in
/// names.
std::string resolveDataFile(const std::string& option, const std::string& arg, const std::string& subfolder,
                            const DataDir& data);
std::string resolveDataFile(const std::string& option, const std::string& arg, const std::string& subfolder);

/// The shipped SDL gamepad mapping database (<data>/input/gamecontrollerdb.txt); empty if there is none.
std::string defaultMappingDb();

}  // namespace pav::trainer

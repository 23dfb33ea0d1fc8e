#include "trainer/session/assets.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "recordings/scenario/config_error.hpp"

// Both come from trainer/session/CMakeLists.txt: the install layout relative to bin/, and this source tree.
#ifndef PAV_INSTALL_DATA_REL
#define PAV_INSTALL_DATA_REL "../share/pavtrainer"
#endif
#ifndef PAV_SOURCE_ASSETS
#define PAV_SOURCE_ASSETS ""
#endif

namespace pav::trainer {
namespace {

namespace fs = std::filesystem;
using recordings::ConfigError;

// Old built-in names kept for compatibility, resolved to the file that now holds them: (subfolder, alias,
// name). `route-autopilot` was the airway autopilot's name before it took the issue's `airway-autopilot`.
struct Alias {
  const char* subfolder;
  const char* alias;
  const char* name;
};
constexpr Alias kAliases[] = {{"pilots", "route-autopilot", "airway-autopilot"}};

bool holdsData(const fs::path& dir) {
  std::error_code ec;
  return !dir.empty() && fs::is_directory(dir / "scenarios", ec);
}

}  // namespace

namespace {
// The process's search, done once (a bad PAVTRAINER_DATA throws on every call: nothing is cached then).
const std::optional<DataDir>& searched() {
  static const std::optional<DataDir> found = findDataDir(defaultDataSearch());
  return found;
}
}  // namespace

DataSearch defaultDataSearch() {
  DataSearch s;
  if (const char* env = std::getenv("PAVTRAINER_DATA")) s.env = env;
  // The running binary, not argv[0]: a symlink in PATH or a relative invocation must not matter.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) s.installed = (exe.parent_path() / PAV_INSTALL_DATA_REL).lexically_normal();
  s.source_assets = PAV_SOURCE_ASSETS;
  return s;
}

std::optional<DataDir> findDataDir(const DataSearch& s) {
  if (s.env && !s.env->empty()) {
    if (!holdsData(*s.env)) {
      throw ConfigError(
          "(environment)", "PAVTRAINER_DATA", *s.env,
          "must be a folder holding scenarios/ (and pilots/, input/, schema/), like share/pavtrainer");
    }
    return DataDir{*s.env, "PAVTRAINER_DATA"};
  }
  if (holdsData(s.installed)) return DataDir{s.installed, "installed"};
  if (holdsData(s.source_assets)) return DataDir{s.source_assets, "source tree"};
  return std::nullopt;
}

const DataDir& dataDir() {
  const auto& found = searched();
  if (!found) {
    const DataSearch s = defaultDataSearch();
    throw ConfigError("(data)", "", "",
                      "no data folder with scenarios/ found: PAVTRAINER_DATA is unset, '" +
                          s.installed.string() + "' (installed) and '" + s.source_assets.string() +
                          "' (source tree) hold none");
  }
  return *found;
}

std::vector<std::string> builtinNames(const DataDir& data, const std::string& subfolder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(data.path / subfolder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".json" && it->is_regular_file(ec))
      names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolveDataFile(const std::string& option, const std::string& arg, const std::string& subfolder,
                            const DataDir& data) {
  std::error_code ec;
  // A path wins over a name, so an existing file of the same name in the working folder is still read.
  if (arg.empty() || fs::is_regular_file(arg, ec) || arg.find('/') != std::string::npos) return arg;
  std::string name = arg.ends_with(".json") ? arg.substr(0, arg.size() - 5) : arg;
  for (const Alias& a : kAliases) {
    if (subfolder == a.subfolder && name == a.alias) name = a.name;
  }
  const fs::path file = data.path / subfolder / (name + ".json");
  if (fs::is_regular_file(file, ec)) return file.string();
  std::string list;
  for (const auto& n : builtinNames(data, subfolder)) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError("(command line)", option, arg,
                    "is neither a file nor a built-in name; built-in (" + (data.path / subfolder).string() +
                        "): " + (list.empty() ? "none" : list));
}

std::string resolveDataFile(const std::string& option, const std::string& arg, const std::string& subfolder) {
  std::error_code ec;
  if (arg.empty() || fs::is_regular_file(arg, ec) || arg.find('/') != std::string::npos) return arg;
  return resolveDataFile(option, arg, subfolder, dataDir());
}

std::string defaultMappingDb() {
  // Missing data is no error here: the database is optional (SDL's own mappings and --mappings remain).
  const auto& found = searched();
  if (!found) return "";
  const fs::path db = found->path / "input" / "gamecontrollerdb.txt";
  std::error_code ec;
  return fs::is_regular_file(db, ec) ? db.string() : "";
}

}  // namespace pav::trainer

// The layering of the source tree as rules on #include lines (docs/architecture.md): each folder names what
// it may not include. Reads every .cpp and .hpp under PAV_SOURCE_DIR's source folders (not tests/, bench/); a
// forbidden include fails with its file, line and the rule it breaks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Include {
  std::string file;  // relative to the source root, '/' separated
  int line = 0;
  std::string path;  // what is between the quotes or angle brackets
};

std::vector<Include> scanIncludes() {
  const fs::path root(PAV_SOURCE_DIR);
  const std::regex include_line(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<Include> out;
  for (const char* folder : {"core", "avoidance", "vehicle", "input", "haptics", "recordings", "trainer"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      const std::string file = entry.path().lexically_relative(root).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      for (int n = 1; std::getline(in, text); ++n) {
        std::smatch m;
        if (std::regex_search(text, m, include_line)) out.push_back({file, n, m[1].str()});
      }
    }
  }
  return out;
}

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}
bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// A file under one of the folders of `where` (space-separated) may not include a path starting with one of
// `forbid`, unless the path starts with `allow_include` or the file is `allow_file`.
struct Rule {
  std::string_view where, forbid, allow_include, allow_file, why;
};

constexpr Rule kRules[] = {
    {"core/", "avoidance/ vehicle/ input/ haptics/ recordings/ trainer/", "", "",
     "core/ is the vocabulary under every folder: it includes none of them"},
    {"avoidance/ vehicle/ input/ haptics/", "recordings/ trainer/", "", "",
     "the modules know no file format and no application"},
    {"recordings/", "trainer/", "", "", "recordings/ never includes trainer/"},
    {"recordings/scenario/", "nlohmann/ recordings/", "recordings/scenario/", "",
     "scenario/ is plain types, the bottom of recordings/: no JSON, formats, session, analysis"},
    {"recordings/scenario/", "fstream filesystem fcntl.h unistd.h", "", "", "scenario/ does no file I/O"},
    {"recordings/json/", "recordings/analysis/", "", "", "the formats do not analyse"},
    {"recordings/json/", "recordings/session/", "", "recordings/json/detail/session_json.hpp",
     "the formats know sessions only in the session format's JSON pieces"},
    {"recordings/session/", "recordings/analysis/", "", "",
     "the session format does not analyse (recordings/analysis/session_read.hpp recomputes summaries)"},
    {"recordings/mcap/", "recordings/", "recordings/mcap/", "", "the MCAP writer stands alone"},
    {"trainer/world/", "recordings/", "recordings/scenario/", "",
     "the world is built from the scenario alone, never from the session format"},
    {"trainer/render/", "trainer/session/ trainer/view/", "", "",
     "drawing knows the world and the figures' data, not the session or the view that call it"},
    {"trainer/view/", "GL/ GLES EGL/", "", "",
     "the view composes trainer/render/gl/'s drawing: no GL of its own"},
    {"trainer/session/runner.",
     "trainer/session/assist.hpp trainer/session/airspace_monitor.hpp trainer/session/haptic_cue.hpp "
     "trainer/session/optical_axes.hpp trainer/session/sagat_probes.hpp trainer/session/lesson.hpp",
     "", "", "the runner knows no component: the scenario's come from scenario_components.hpp"},
    {"avoidance/ vehicle/ input/ haptics/ recordings/ trainer/world/ trainer/render/ trainer/session/ "
     "trainer/safety/ trainer/study/ trainer/report/ trainer/export/ trainer/view/",
     "trainer/cli/", "", "", "the command line is the top: no library includes it"},
    {"trainer/cli/", "sys/wait.h spawn.h sys/prctl.h", "", "",
     "the command line is wiring only: processes are started by trainer/study/pool.hpp"},
};

// Whether s starts with one of the space-separated prefixes.
bool startsWithAny(std::string_view s, std::string_view prefixes) {
  while (!prefixes.empty()) {
    const auto space = prefixes.find(' ');
    if (startsWith(s, prefixes.substr(0, space))) return true;
    prefixes = space == std::string_view::npos ? std::string_view() : prefixes.substr(space + 1);
  }
  return false;
}

// Analysis files that still parse JSON themselves (nlohmann in their .cpp, or the readers' private helpers);
// their parsing is to move into recordings/json/. Only shrink this list.
constexpr std::string_view kJsonInAnalysis[] = {
    "recordings/analysis/analysis.cpp", "recordings/analysis/progress.cpp", "recordings/analysis/lesson.cpp"};

bool jsonAllowed(const std::string& file) {
  return startsWith(file, "recordings/json/") || startsWith(file, "recordings/session/") ||
         std::find(std::begin(kJsonInAnalysis), std::end(kJsonInAnalysis), file) != std::end(kJsonInAnalysis);
}

// The broken rule for one include, or empty.
std::string violation(const Include& inc) {
  for (const auto& r : kRules) {
    if (!startsWithAny(inc.file, r.where) || !startsWithAny(inc.path, r.forbid)) continue;
    if (!r.allow_include.empty() && startsWith(inc.path, r.allow_include)) continue;
    if (!r.allow_file.empty() && inc.file == r.allow_file) continue;
    return std::string(r.why);
  }
  if (startsWith(inc.path, "nlohmann/")) {
    if (endsWith(inc.file, ".hpp") && !startsWith(inc.file, "recordings/json/"))
      return "only recordings/json/'s headers include nlohmann";
    if (!jsonAllowed(inc.file))
      return "only recordings/json/ and recordings/session/ .cpp files use nlohmann";
  }
  if (startsWith(inc.path, "recordings/json/detail/") && !jsonAllowed(inc.file))
    return "recordings/json/detail/ (nlohmann in its headers) is private to recordings/json and session";
  return "";
}

}  // namespace

TEST_CASE("include rules: every folder includes only what docs/architecture.md allows it", "[unit]") {
  const auto includes = scanIncludes();
  // The scan sees the tree (a wrong root would pass every rule vacuously).
  for (const char* folder :
       {"core/", "trainer/render/", "trainer/view/", "recordings/scenario/", "recordings/json/",
        "recordings/session/", "recordings/analysis/", "trainer/world/", "avoidance/"}) {
    INFO(folder);
    CHECK(std::any_of(includes.begin(), includes.end(),
                      [&](const Include& i) { return startsWith(i.file, folder); }));
  }
  std::vector<std::string> broken;
  for (const auto& inc : includes) {
    if (const auto why = violation(inc); !why.empty())
      broken.push_back(inc.file + ":" + std::to_string(inc.line) + ": #include " + inc.path + ": " + why);
  }
  for (const auto& b : broken) UNSCOPED_INFO(b);
  CHECK(broken.empty());
}

TEST_CASE("include rules: a forbidden include is reported", "[unit]") {
  // A file, an include, and whether a rule forbids it (both answers of each rule are asked).
  struct Case {
    const char* file;
    const char* path;
    bool forbidden;
  };
  constexpr Case kCases[] = {
      {"trainer/world/world.cpp", "recordings/session/session.hpp", true},
      {"trainer/world/world.cpp", "recordings/scenario/scenario.hpp", false},
      {"recordings/scenario/scenario.hpp", "nlohmann/json.hpp", true},
      {"recordings/session/session.hpp", "nlohmann/json.hpp", true},
      {"recordings/session/session.cpp", "nlohmann/json.hpp", false},
      {"trainer/session/pilots.cpp", "recordings/json/detail/json_read.hpp", true},
      {"recordings/session/session_io.cpp", "recordings/analysis/metrics.hpp", true},
      {"recordings/analysis/metrics.cpp", "trainer/session/runner.hpp", true},
      {"haptics/law.cpp", "recordings/scenario/scenario.hpp", true},
      {"input/joystick.cpp", "trainer/cli/common.hpp", true},
      {"recordings/scenario/polygon.cpp", "fstream", true},
      {"recordings/mcap/writer.cpp", "recordings/session/session.hpp", true},
      {"trainer/study/batch.cpp", "trainer/cli/common.hpp", true},
      {"trainer/cli/batch.cpp", "sys/wait.h", true},
      {"trainer/study/pool.cpp", "sys/wait.h", false},
      {"core/check.hpp", "avoidance/field.hpp", true},
      {"core/random.hpp", "core/units.hpp", false},
      {"avoidance/filter.cpp", "core/check.hpp", false},
      {"trainer/render/gl/render.cpp", "trainer/session/sensor.hpp", true},
      {"trainer/render/charts/line_plot.cpp", "trainer/view/hud.hpp", true},
      {"trainer/render/gl/scene.cpp", "trainer/world/world.hpp", false},
      {"trainer/view/hud_draw.cpp", "GL/gl.h", true},
      {"trainer/view/view_renderer.cpp", "GL/osmesa.h", true},
      {"trainer/view/hud_draw.cpp", "trainer/render/gl/overlay.hpp", false},
      {"trainer/session/runner.cpp", "trainer/session/assist.hpp", true},
      {"trainer/session/runner.hpp", "trainer/session/haptic_cue.hpp", true},
      {"trainer/session/runner.cpp", "trainer/session/scenario_components.hpp", false},
      {"trainer/session/scenario_components.cpp", "trainer/session/assist.hpp", false},
  };
  for (const Case& c : kCases) {
    INFO(c.file << " includes " << c.path);
    CHECK(violation({c.file, 1, c.path}).empty() != c.forbidden);
  }
}

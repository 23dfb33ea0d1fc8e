#include "trainer/report/safety_section.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "recordings/scenario/config_error.hpp"
#include "trainer/report/html.hpp"
#include "trainer/report/svg.hpp"
#include "trainer/safety/suite.hpp"

namespace pav::report {
namespace {

namespace fs = std::filesystem;
using recordings::ConfigError;
using StatRow = std::map<std::string, std::string>;  // key -> value of one stats[i]

// A suite output's stats[i] rows and its count and seed.
struct SuiteLeaves {
  std::map<std::size_t, StatRow> stats;
  std::string count, seed;
};

SuiteLeaves suiteLeaves(const std::vector<recordings::FlatLeaf>& leaves) {
  SuiteLeaves s;
  for (const auto& l : leaves) {
    if (l.path == "count") s.count = l.value;
    if (l.path == "seed") s.seed = l.value;
    if (l.path.rfind("stats[", 0) != 0) continue;
    const auto close = l.path.find(']');
    if (close == std::string::npos || close + 2 > l.path.size()) continue;
    const std::size_t i = std::stoul(l.path.substr(6, close - 6));
    s.stats[i][l.path.substr(close + 2)] = l.value;
  }
  return s;
}

std::string field(const StatRow& r, const char* key) {
  return r.count(key) ? r.at(key) : "";
}

double value(const StatRow& r, const std::string& k) {
  const auto it = r.find(k);
  if (it == r.end()) return std::nan("");
  try {
    return std::stod(it->second);
  } catch (...) {
    return std::nan("");
  }
}

std::string collisionChart(const std::map<std::size_t, StatRow>& stats, std::size_t index) {
  std::vector<std::string> families, conditions;
  for (const auto& [i, row] : stats) {
    const auto f = field(row, "family"), c = field(row, "condition");
    if (std::find(families.begin(), families.end(), f) == families.end()) families.push_back(f);
    if (std::find(conditions.begin(), conditions.end(), c) == conditions.end()) conditions.push_back(c);
  }
  ErrorBarChart chart;
  chart.id = "safety-collision-rate-" + std::to_string(index);
  chart.title = "collision rate per encounter family (95 % Wilson interval)";
  chart.x_label = "encounter family";
  chart.y_label = "collision rate [fraction of encounters]";
  chart.categories = families;
  for (std::size_t j = 0; j < conditions.size(); ++j) {
    ErrorSeries ser{conditions[j], paletteColour(j), {}};
    for (const auto& [i, row] : stats) {
      if (!row.count("condition") || row.at("condition") != conditions[j]) continue;
      ser.points.push_back({field(row, "family"), value(row, "collision_rate"), value(row, "collision_ci[0]"),
                            value(row, "collision_ci[1]"), ""});
    }
    chart.series.push_back(std::move(ser));
  }
  return errorBarChartSvg(chart, kWidth, 320) + "\n";
}

std::string statsTable(const std::map<std::size_t, StatRow>& stats) {
  static const std::pair<const char*, const char*> kCols[] = {{"family", "family"},
                                                              {"condition", "condition"},
                                                              {"n", "n"},
                                                              {"collided", "collided"},
                                                              {"collision_rate", "collision rate"},
                                                              {"", "95 % CI"},
                                                              {"contacts_mean", "contacts / enc."},
                                                              {"clearance_median_m", "closest median [m]"},
                                                              {"clearance_min_m", "closest min [m]"},
                                                              {"standoff_median_m", "stand-off median [m]"},
                                                              {"reversals_mean", "force reversals / enc."},
                                                              {"bounces_mean", "bounces / enc."},
                                                              {"reached_rate", "target reached"},
                                                              {"time_ratio_median", "time / straight path"}};
  Table t;
  t.cls = "safety";
  for (const auto& c : kCols) t.head.push_back(c.second);
  for (const auto& [i, row] : stats) {
    std::vector<std::string> cells;
    for (const auto& c : kCols) {
      if (!*c.first) {
        cells.push_back("[" + num(value(row, "collision_ci[0]")) + ", " + num(value(row, "collision_ci[1]")) +
                        "]");
        continue;
      }
      const auto it = row.find(c.first);
      if (it == row.end() || it->second == "null") {
        cells.push_back("");
        continue;
      }
      const double v = value(row, c.first);
      cells.push_back(std::isfinite(v) ? num(v) : esc(it->second));
    }
    t.rows.push_back(cells);
  }
  return tableHtml(t);
}

// The suite's parameters as a batch's study.json holds them.
struct SuiteFolder {
  bool is_suite = false;
  std::string mode = "both", count = "0", seed = "0", pilot = "careless";
  bool ablation = false;
};

SuiteFolder suiteFolder(const fs::path& study) {
  SuiteFolder f;
  std::string kind;
  bool is_study = false;
  for (const auto& l : recordings::flattenJsonFile(study.string())) {
    if (l.path == "format") is_study = l.value == "pavtrainer-study";
    if (l.path == "kind") kind = l.value;
    if (l.path == "experiment.mode") f.mode = l.value;
    if (l.path == "experiment.pilot") f.pilot = l.value;
    if (l.path == "experiment.ablation") f.ablation = l.value == "true";
    if (l.path == "experiment.count") f.count = l.value;
    if (l.path == "experiment.seed") f.seed = l.value;
  }
  f.is_suite = is_study && kind == "safety";
  return f;
}

// Every cell's result line, in encounter and condition order.
std::vector<safety::RunResult> cellResults(const fs::path& dir, std::size_t conditions,
                                           const std::string& mode) {
  std::error_code ec;
  std::vector<fs::path> cells;
  for (const auto& e : fs::directory_iterator(dir / "safety", ec))
    if (e.path().extension() == ".txt") cells.push_back(e.path());
  std::sort(cells.begin(), cells.end());
  std::vector<safety::RunResult> results;
  for (const auto& c : cells) {
    std::ifstream in(c);
    std::string hash, line;
    std::getline(in, hash);
    std::getline(in, line);
    try {
      results.push_back(safety::parseResultLine(line));
    } catch (const std::exception& e) {
      throw ConfigError(c.string(), "line 2", line.substr(0, 60), e.what());
    }
    if (results.back().condition >= conditions)
      throw ConfigError(c.string(), "condition", std::to_string(results.back().condition),
                        "is not a condition of mode " + mode);
  }
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
    return std::tie(a.index, a.condition) < std::tie(b.index, b.condition);
  });
  return results;
}

}  // namespace

std::string safetySection(const fs::path& file, const std::string& rel,
                          const std::vector<recordings::FlatLeaf>& leaves, std::size_t index) {
  const auto s = suiteLeaves(leaves);
  if (s.stats.empty())
    throw ConfigError(file.string(), "stats", "(missing)", "a safety suite output needs its stats");
  std::string html =
      "<h3>" + esc(rel) + " (" + esc(s.count) + " encounters, seed " + esc(s.seed) + ")</h3>\n";
  html += collisionChart(s.stats, index);
  return html + statsTable(s.stats);
}

std::vector<recordings::FlatLeaf> studySafety(const fs::path& dir) {
  std::error_code ec;
  const fs::path study = dir / "study.json";
  if (!fs::is_regular_file(study, ec) || !fs::is_directory(dir / "safety", ec)) return {};
  const auto f = suiteFolder(study);
  if (!f.is_suite) return {};
  std::vector<safety::Condition> conds;
  try {
    conds = safety::conditions(f.mode, f.ablation, f.pilot);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(study.string(), "experiment.mode", f.mode, e.what());
  }
  const auto results = cellResults(dir, conds.size(), f.mode);
  if (results.empty()) return {};
  const auto stats = safety::summarise(results, conds);
  std::uint64_t n = 0, sd = 0;
  try {
    n = std::stoull(f.count), sd = std::stoull(f.seed);
  } catch (const std::exception&) {
    throw ConfigError(study.string(), "experiment.count, seed", f.count + ", " + f.seed,
                      "must be whole numbers");
  }
  return recordings::flattenJson(safety::jsonText(stats, results, conds, static_cast<std::size_t>(n), sd),
                                 study.string());
}

}  // namespace pav::report

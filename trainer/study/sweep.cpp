#include "trainer/study/sweep.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/text.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/mcap/json_text.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/csv.hpp"
#include "recordings/session/output_policy.hpp"
#include "trainer/render/charts/overlay_plot.hpp"
#include "trainer/session/assets.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/pool.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;

SweepAxis parseSweepAxis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("(command line)", "--set", text, "must be KEY=V1,V2,... (e.g. field.mu=10,20,40)");
  SweepAxis axis{text.substr(0, eq), {}};
  const std::string list = text.substr(eq + 1);
  axis.values = core::splitAt(list, ',');
  for (const auto& v : axis.values)
    if (v.empty())
      throw ConfigError("(command line)", "--set", text,
                        list.empty() ? "has no values: give KEY=V1,V2,..."
                                     : "has an empty value in its list (V1,V2,... each non-empty)");
  return axis;
}

std::vector<std::vector<std::string>> sweepGrid(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> cells{{}};
  for (const auto& axis : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& cell : cells) {
      for (const auto& v : axis.values) {
        next.push_back(cell);
        next.back().push_back(axis.key + "=" + v);
      }
    }
    cells = std::move(next);
  }
  return cells;
}

std::string sweepLabel(const std::vector<SweepAxis>& axes, const std::vector<std::string>& cell) {
  bool any_varies = false;
  for (const auto& a : axes) any_varies = any_varies || a.values.size() > 1;
  std::string label;
  for (std::size_t k = 0; k < axes.size() && k < cell.size(); ++k) {
    if (any_varies && axes[k].values.size() < 2) continue;
    label += (label.empty() ? "" : ", ") + cell[k];
  }
  return label;
}

namespace {

// The analysis columns defined in some flown cell, in analyze's order.
std::vector<std::size_t> definedColumns(const std::vector<SweepCell>& cells) {
  std::vector<std::size_t> cols;
  for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k) {
    for (const auto& c : cells) {
      if (c.exit_code == 0 && recordings::analysisColumnValue(k, c.analyzed.a)) {
        cols.push_back(k);
        break;
      }
    }
  }
  return cols;
}

std::string number(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// A cell's value of column k as text ("" undefined, "failed" for a cell that did not fly).
std::string cellValue(const SweepCell& c, std::size_t k, const char* format) {
  if (c.exit_code != 0) return "";
  const auto v = recordings::analysisColumnValue(k, c.analyzed.a);
  return v ? number(*v, format) : "";
}

std::string cellFileName(std::size_t k, const std::string& label) {
  std::string name = number(static_cast<double>(k + 1), "%02.0f") + "_";
  for (const char ch : label) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '=' || ch == '-' ||
                      ch == '+' || ch == '_';
    if (ch == ',') continue;  // "a=1, b=2": the space after it becomes the one separator
    name += keep ? ch : '_';
  }
  return name + ".json";
}

}  // namespace

std::string sweepTable(const std::vector<SweepCell>& cells) {
  std::string t;
  for (std::size_t k = 0; k < cells.size(); ++k)
    t += "#" + std::to_string(k + 1) + "  " + cells[k].label + "  " + cells[k].session + "\n";
  const auto row = [&t](const std::string& head, const std::vector<std::string>& values) {
    t += head;
    t.append(head.size() < 36 ? 36 - head.size() : 1, ' ');
    for (const auto& v : values) {
      t.append(v.size() < 12 ? 12 - v.size() : 1, ' ');
      t += v;
    }
    t += "\n";
  };
  std::vector<std::string> heads, outcomes;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    heads.push_back("#" + std::to_string(k + 1));
    outcomes.push_back(cells[k].exit_code == 0 ? cells[k].analyzed.summary.outcome
                                               : "exit " + std::to_string(cells[k].exit_code));
  }
  row("metric [unit]", heads);
  row("outcome", outcomes);
  for (const std::size_t col : definedColumns(cells)) {
    std::vector<std::string> values;
    for (const auto& c : cells) {
      const std::string v = cellValue(c, col, "%.4g");
      values.push_back(v.empty() ? "-" : v);
    }
    const std::string unit = recordings::analysisColumnUnit(col);
    row(std::string(recordings::analysisColumnName(col)) + (unit.empty() ? "" : " [" + unit + "]"), values);
  }
  return t;
}

std::string sweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepCell>& cells) {
  std::string csv = "cell,label,session";
  for (const auto& a : axes) csv += "," + recordings::csvField(a.key);
  csv += ",status,outcome";
  for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k)
    csv += std::string(",") + recordings::analysisColumnName(k);
  csv += "\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    csv +=
        std::to_string(i + 1) + "," + recordings::csvField(c.label) + "," + recordings::csvField(c.session);
    for (const auto& o : c.overrides) csv += "," + recordings::csvField(o.substr(o.find('=') + 1));
    const bool ok = c.exit_code == 0;
    csv += "," + (ok ? c.analyzed.a.status : "exit " + std::to_string(c.exit_code)) + "," +
           (ok ? c.analyzed.summary.outcome : "");
    for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k) csv += "," + cellValue(c, k, "%.17g");
    csv += "\n";
  }
  return csv;
}

std::string sweepJson(const std::string& scenario, const std::vector<SweepAxis>& axes,
                      const std::vector<SweepCell>& cells) {
  mcap::JsonText j;  // numbers as the shortest text that reads back the same; NaN and infinities null
  j.beginObject().key("scenario").string(scenario).key("axes").beginArray();
  for (const auto& a : axes) {
    j.beginObject().key("key").string(a.key).key("values").beginArray();
    for (const auto& v : a.values) j.string(v);
    j.endArray().endObject();
  }
  j.endArray().key("cells").beginArray();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    const bool ok = c.exit_code == 0;
    j.beginObject().key("cell").integer(static_cast<std::int64_t>(i + 1));
    j.key("label").string(c.label).key("session").string(c.session).key("set").beginObject();
    for (const auto& o : c.overrides) j.key(o.substr(0, o.find('='))).string(o.substr(o.find('=') + 1));
    j.endObject().key("exit_code").integer(c.exit_code);
    j.key("status").string(ok ? c.analyzed.a.status : "failed").key("outcome");
    if (ok) {
      j.string(c.analyzed.summary.outcome);
    } else {
      j.null();
    }
    j.key("metrics").beginObject();
    for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k) {
      const auto v = ok ? recordings::analysisColumnValue(k, c.analyzed.a) : std::nullopt;
      j.key(recordings::analysisColumnName(k));
      if (v) {
        j.number(*v);
      } else {
        j.null();
      }
    }
    j.endObject().endObject();
  }
  j.endArray().endObject();
  return j.take() + "\n";
}

namespace {

// What is flown, checked whole before anything is written.
struct SweepPlan {
  std::string scenario;  // its path
  std::vector<SweepAxis> axes;
  std::vector<SweepCell> cells;
  std::size_t jobs = 1;
  std::vector<std::string> fixed_args;  // --seed, --duration, --overwrite for every cell
  std::vector<std::string> outputs;     // the figures and the tables
};

std::vector<SweepAxis> sweepAxes(const std::vector<std::string>& sets) {
  if (sets.empty())
    throw ConfigError("(command line)", "--set", "(missing)",
                      "is required: at least one KEY=V1,V2,... to sweep (e.g. field.mu=10,20,40)");
  std::vector<SweepAxis> axes;
  std::set<std::string> keys;
  for (const auto& s : sets) {
    axes.push_back(parseSweepAxis(s));
    if (!keys.insert(axes.back().key).second)
      throw ConfigError("(command line)", "--set", s,
                        "sweeps a key an earlier --set sweeps: one --set per key");
  }
  return axes;
}

SweepPlan planSweep(const SweepRequest& o) {
  SweepPlan p;
  p.axes = sweepAxes(o.sets);
  if (o.scenario.empty()) throw ConfigError("(command line)", "--scenario", "(missing)", "is required");
  p.scenario = trainer::resolveDataFile("--scenario", o.scenario, "scenarios");
  recordings::checkInputFile("--scenario", p.scenario);
  const auto base = recordings::loadScenario(p.scenario);
  const auto grid = sweepGrid(p.axes);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    (void)recordings::applyOverrides(base, grid[k]);  // an unknown key or a bad value: refused here
    SweepCell c;
    c.overrides = grid[k];
    c.label = sweepLabel(p.axes, grid[k]);
    c.session = (fs::path(o.out) / cellFileName(k, c.label)).string();
    p.cells.push_back(c);
  }
  p.jobs = parseUnsigned("--jobs", o.jobs);
  if (p.jobs < 1) throw ConfigError("(command line)", "--jobs", o.jobs, "must be >= 1 processes");
  if (!o.seed.empty()) p.fixed_args = {"--seed", std::to_string(parseUnsigned("--seed", o.seed))};
  if (o.duration_s) {
    if (!(std::isfinite(*o.duration_s) && *o.duration_s > 0))
      throw ConfigError("(command line)", "--duration", number(*o.duration_s, "%g"),
                        "must be a finite number of seconds > 0");
    p.fixed_args.insert(p.fixed_args.end(), {"--duration", number(*o.duration_s, "%.17g")});
  }
  if (o.overwrite) p.fixed_args.push_back("--overwrite");
  if (o.out.empty()) throw ConfigError("(command line)", "--out", "(missing)", "is required: the folder");
  std::error_code ec;
  if (fs::exists(o.out, ec) && !fs::is_directory(o.out, ec))
    throw ConfigError("(command line)", "--out", o.out, "is a file, not a folder");
  for (const char* f : {"overlay-flight.png", "overlay-trajectory-top.png", "overlay-trajectory-side.png",
                        "sweep.csv", "sweep.json"})
    p.outputs.push_back((fs::path(o.out) / f).string());
  return p;
}

// The folder made (the output checks want it to exist), then the file policy over every output.
void prepareFolder(const SweepRequest& o, const SweepPlan& p) {
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw ConfigError("(command line)", "--out", o.out, "cannot be created: " + ec.message());
  std::vector<recordings::OutputFile> outputs;
  for (const auto& c : p.cells)
    outputs.push_back({"--out", c.session, recordings::OutputKind::kSessionWithJournal});
  for (const auto& f : p.outputs) outputs.push_back({"--out", f, recordings::OutputKind::kDerived});
  recordings::checkOutputs({p.scenario}, outputs, o.overwrite);
}

std::vector<std::string> cellArgs(const SweepPlan& p, const SweepCell& c) {
  std::vector<std::string> args = {"fly", "--scenario", p.scenario};
  for (const auto& s : c.overrides) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--record", c.session});
  args.insert(args.end(), p.fixed_args.begin(), p.fixed_args.end());
  return args;
}

// The overlay of the cells that flew, and the table as text, CSV and JSON.
void writeResults(const SweepPlan& p) {
  std::vector<recordings::Session> sessions;
  std::vector<std::string> labels;
  for (const auto& c : p.cells) {
    if (c.exit_code != 0) continue;
    sessions.push_back(recordings::readSession(c.session));
    labels.push_back(c.label);
  }
  const fs::path dir = fs::path(p.outputs.front()).parent_path();
  if (!sessions.empty()) {
    for (const auto& f : trainer::writeOverlayFigures(sessions, labels, dir.string()))
      std::printf("figure       %s\n", f.c_str());
  }
  recordings::writeFileAtomically((dir / "sweep.csv").string(), sweepCsv(p.axes, p.cells));
  recordings::writeFileAtomically((dir / "sweep.json").string(), sweepJson(p.scenario, p.axes, p.cells));
  std::printf("table        %s, %s\n\n%s", (dir / "sweep.csv").c_str(), (dir / "sweep.json").c_str(),
              sweepTable(p.cells).c_str());
}

}  // namespace

int runSweep(const SweepRequest& o, const FlyCell& fly) {
  auto p = planSweep(o);
  prepareFolder(o, p);
  std::printf("sweep        %s: %zu cells in %zu processes\n", p.scenario.c_str(), p.cells.size(),
              std::min(p.jobs, p.cells.size()));
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  std::size_t failed = 0;
  const auto pool = runPool(
      p.cells.size(), {p.jobs, false}, [&](std::size_t k) { return fly(cellArgs(p, p.cells[k]), nullptr); },
      [&](const TaskEnd& end) {
        p.cells[end.task].exit_code = end.exitCode();
        if (end.ok()) return;
        ++failed;
        std::printf("cell %zu: FAILED (exit %d; its message is above)\n", end.task + 1, end.exitCode());
      });
  if (pool.signal) {
    std::printf("stopped      by signal %d: no table written\n", pool.signal);
    return 128 + pool.signal;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("flown        %zu cells (%zu failed) in %.2f s wall time\n", p.cells.size(), failed, wall);
  for (auto& c : p.cells)
    if (c.exit_code == 0) c.analyzed = analyzeSessionFile(c.session);
  writeResults(p);
  return failed > 0 ? 1 : 0;
}

}  // namespace pav::study

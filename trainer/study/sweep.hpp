// pavtrainer sweep (docs/sweep.md): the engineer's parameter study. Each --set KEY=V1,V2,... is an axis; the
// grid (their cartesian product) is flown cell by cell as `pavtrainer fly --set KEY=V ...`, N processes at a
// time in the one process pool (pool.hpp), each cell's session recorded in the folder; then the overlay
// figures (trainer/render/charts/overlay_plot.hpp), each run labelled by the values that differ, and the
// summary metrics per cell as a table (standard output), CSV and JSON.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "recordings/analysis/session_analysis.hpp"
#include "trainer/study/batch.hpp"

namespace pav::study {

/// One --set KEY=V1,V2,...: a scenario key and its values in the order given (one value: a fixed override).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Reads one --set. A missing '=', an empty key, an empty list or an empty value between commas is a
/// recordings::ConfigError naming --set and the text.
SweepAxis parseSweepAxis(const std::string& text);

/// The grid's cells, the first axis varying slowest: each cell's overrides, "KEY=VALUE" in axis order.
std::vector<std::vector<std::string>> sweepGrid(const std::vector<SweepAxis>& axes);

/// A cell's label: the overrides of the axes with more than one value ("field.mu=10, assist.mode=paper"),
/// every override when no axis has two.
std::string sweepLabel(const std::vector<SweepAxis>& axes, const std::vector<std::string>& cell);

/// What `pavtrainer sweep` was given.
struct SweepRequest {
  std::string scenario;           // a file or a built-in name
  std::vector<std::string> sets;  // KEY=V1,V2,... each
  std::string jobs = "1";         // processes at once, text read strictly (parseUnsigned)
  std::string seed;               // empty: the scenario's
  std::optional<double> duration_s;
  std::string out;         // the folder
  bool overwrite = false;  // replace the cells' sessions of an earlier sweep into the folder
};

/// One flown cell as the table shows it.
struct SweepCell {
  std::vector<std::string> overrides;
  std::string label, session;  // session: its path
  int exit_code = 0;
  recordings::AnalyzedFile analyzed;  // when exit_code == 0
};

/// The table of the cells' summary metrics: a column per cell (#1, #2, ... keyed above the rows) and a row
/// for the outcome and each metric defined in some cell (analyze's columns,
/// recordings/analysis/analysis.hpp).
std::string sweepTable(const std::vector<SweepCell>& cells);
/// One row per cell: cell, label, session, a column per axis key, status, outcome, then every metric column
/// (empty where undefined).
std::string sweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepCell>& cells);
/// {"scenario", "axes": [{key, values}], "cells": [{cell, label, session, set: {KEY: VALUE}, status, outcome,
/// metrics: {NAME: number | null}}]}.
std::string sweepJson(const std::string& scenario, const std::vector<SweepAxis>& axes,
                      const std::vector<SweepCell>& cells);

/// Checks everything (every cell's scenario resolved with its overrides) before anything is written, flies
/// the grid, writes the figures and the table. Returns 0, 1 when a cell failed, 128 + the signal that stopped
/// it. Bad input: recordings::ConfigError naming the option and the value, nothing written.
int runSweep(const SweepRequest& request, const FlyCell& fly);

}  // namespace pav::study

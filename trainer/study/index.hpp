// The study index (docs/studies.md): DIR/study.sqlite, one row per cell, tidy metrics, the safety suite's
// results. Concurrent cells write it under SQLite's own locking: WAL, a 60 s busy timeout, each cell's rows
// in one BEGIN IMMEDIATE transaction. SQLite only in index.cpp.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "trainer/safety/suite.hpp"

namespace pav::study {

struct CellRow {
  std::int64_t cell = 0;
  std::string config_hash, status, participant, condition, scenario, session, outcome;
  std::int64_t position = 0;
  std::uint64_t seed = 0;
  std::string started_utc, finished_utc, host, error;
  double wall_s = 0.0;
  std::int64_t pid = 0;
  // A lesson cell (docs/studies.md#lessons): the lesson's name as the experiment lists it, and its result
  // (none while running, after a failure, or for a scenario cell).
  std::string lesson;
  std::optional<bool> lesson_passed;
  std::optional<double> lesson_score, lesson_max_score;
};

struct MetricRow {
  std::string metric, unit;
  std::optional<double> value;
};

/// A safety cell's row: the suite's result of the flight, and its exact line.
struct SafetyRow {
  std::int64_t cell = 0, encounter = 0;
  std::string family, condition;
  safety::RunResult result;
  std::string line;
};

class StudyIndex {
 public:
  /// Opens (creates) the database and its tables; meta goes into the study table (INSERT OR IGNORE). Throws
  /// std::runtime_error for a file that is not a study index: not a database, a cells table of another
  /// layout; with verify also one that fails SQLite's quick_check (damaged pages; it reads the whole file).
  StudyIndex(const std::string& path, const std::map<std::string, std::string>& meta, bool verify = false);
  ~StudyIndex();
  StudyIndex(const StudyIndex&) = delete;
  StudyIndex& operator=(const StudyIndex&) = delete;

  /// The cell starts: its row (status "running", runs + 1), replacing an earlier row's values.
  void started(const CellRow& row);
  /// The cell ended: its row updated, its metrics (and safety row) replaced, in one transaction.
  void finished(const CellRow& row, const std::vector<MetricRow>& metrics,
                const std::optional<SafetyRow>& safety);
  /// Every row of the cells table, by cell.
  std::vector<CellRow> cells();
  /// Every safety row's line, by cell.
  std::vector<std::string> safetyLines();
  /// The cells table of an existing index, opened read-only (a report or analyze reads it while cells may
  /// still be writing). Throws std::runtime_error when path is no readable index.
  static std::vector<CellRow> readCells(const std::string& path);
  /// The metrics table of an existing index, opened read-only: cell -> metric -> value (NULL: undefined).
  static std::map<std::int64_t, std::map<std::string, std::optional<double>>> readMetrics(
      const std::string& path);

 private:
  void exec(const char* sql);
  void* db_ = nullptr;
  std::string path_;
};

}  // namespace pav::study

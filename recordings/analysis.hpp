// `pavtrainer analyze` and `export`: metrics per session and per condition,
// as a table, CSV and JSON; frames as wide CSV. Definitions: docs/metrics.md.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recordings/session.hpp"

namespace pav::recordings {

/// One metric: its column name, unit, and how to read it (empty: not defined for that session).
struct MetricDef {
  const char* name;
  const char* unit;
  std::optional<double> (*get)(const Metrics&);
};

/// Every metric, in column order.
std::span<const MetricDef> metricDefs();

struct AnalyzedSession {
  std::string path, participant, condition, status;
  Metrics metrics;
};

/// Mean and sample standard deviation (n - 1) per metric over the sessions of one condition; sessions where
/// a metric is undefined are left out of that metric (n_defined says how many remain).
struct ConditionStats {
  std::string condition;
  std::size_t n_sessions = 0;
  std::vector<std::size_t> n_defined;
  std::vector<std::optional<double>> mean, sd;
};

std::vector<ConditionStats> byCondition(std::span<const AnalyzedSession> sessions);

std::string analysisTable(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);
/// Rows: one per session (kind "session"), then per condition "mean" and "sd" rows; empty cells for
/// undefined.
std::string analysisCsv(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);
std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);

/// Frames as one wide CSV (time strictly increasing; empty cells where a value is absent or NaN).
std::string framesCsv(const Session& session);

/// framesCsv in two passes over the frames, for a session too long to hold (`export` streams the file twice):
/// scan() every frame (the columns: optional fields some frame has, component fields), then header(), then
/// row() for the same frames in the same order. A frame whose time does not increase is left out of both.
class FramesCsv {
 public:
  FramesCsv();
  ~FramesCsv();
  FramesCsv(const FramesCsv&) = delete;
  FramesCsv& operator=(const FramesCsv&) = delete;

  void scan(const Frame& f);
  std::string header() const;  // with its newline
  /// Appends f's row (with its newline) to out; returns false, appending nothing, for a left-out frame.
  bool row(const Frame& f, std::string& out);

 private:
  struct Layout;
  std::unique_ptr<Layout> layout_;
  double scan_t_, row_t_;
};

}  // namespace pav::recordings

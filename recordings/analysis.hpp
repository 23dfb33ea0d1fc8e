// `pavtrainer analyze` and `export`: metrics per session and per condition,
// as a table, CSV and JSON; frames as wide CSV. Definitions: docs/metrics.md.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "recordings/airspace.hpp"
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

/// An airspace metric (docs/metrics.md, "Airspace columns"): undefined for a session without an airspace,
/// and for one whose scenario lacks the part it measures (no gates: no gate counts; no traffic: no LoS).
struct AirspaceMetricDef {
  const char* name;
  const char* unit;
  std::optional<double> (*get)(const AirspaceMetrics&);
};

/// Every airspace metric, in column order: the CSV, long CSV, JSON and summary columns after metricDefs().
std::span<const AirspaceMetricDef> airspaceMetricDefs();

struct AnalyzedSession {
  std::string path, participant, condition, status;
  Metrics metrics;
  bool assist = true;                                      // header: the assist correction was on
  std::optional<AirspaceMetrics> airspace = std::nullopt;  // a session with an airspace or traffic
};

/// The columns of analyze's files: metricDefs() then airspaceMetricDefs(); a value is empty where undefined.
std::size_t analysisColumnCount();
const char* analysisColumnName(std::size_t k);
const char* analysisColumnUnit(std::size_t k);
std::optional<double> analysisColumnValue(std::size_t k, const AnalyzedSession& s);

/// Mean and sample standard deviation (n - 1) per column (analysisColumnName) over the sessions of one
/// condition; sessions where a metric is undefined are left out of that metric (n_defined says how many
/// remain).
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
/// One row per session only (kind "session"): the wide table a model fits without filtering.
std::string analysisSessionsCsv(std::span<const AnalyzedSession> sessions);
/// Tidy: session,participant,condition,assist,metric,value,unit, one row per session and metric (value empty
/// where undefined), sessions in the order given, metrics in metricDefs() order.
std::string analysisLongCsv(std::span<const AnalyzedSession> sessions);
/// The per-condition summaries on their own: condition,metric,unit,n_defined,n_sessions,mean,sd.
std::string analysisSummaryCsv(std::span<const ConditionStats> stats);
std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);

/// A within-subject comparison of one metric between two conditions (docs/studies.md): per participant, the
/// mean over their sessions of each condition (scenarios and seeds pooled); d = mean_b - mean_a over the
/// participants who have both defined; its mean, sample sd, standard error and a t-based 95 % confidence
/// interval (Student's t, n - 1 degrees of freedom). Undefined (nullopt) where n is too small (sd: n < 2).
struct PairedComparison {
  std::string metric, unit, condition_a, condition_b;
  std::size_t n = 0;  // participants with both
  std::optional<double> mean_a, mean_b, mean_diff, sd_diff, se_diff, t_crit, ci_low, ci_high, t;
};

/// Every pair of conditions (a before b in order of first appearance) for every metric, metrics in
/// metricDefs() order. Empty with fewer than two conditions.
std::vector<PairedComparison> withinSubject(std::span<const AnalyzedSession> sessions);
/// The quantile of Student's t distribution with df degrees of freedom at probability p in (0, 1).
double studentTQuantile(double p, double df);
/// The comparisons as a table (metrics with at least 2 participants), as tidy CSV
/// (metric,unit,condition_a,condition_b,n,mean_a,mean_b,mean_diff,sd_diff,se_diff,t_crit,ci_low,ci_high,t;
/// empty cells where undefined) and as a JSON array of the same keys.
std::string pairedTable(std::span<const PairedComparison> paired);
std::string pairedCsv(std::span<const PairedComparison> paired);
std::string analysisJson(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats,
                         std::span<const PairedComparison> paired);

/// Frames as one wide CSV (time strictly increasing; empty cells where a value is absent or NaN). The t
/// column is tick / physics_hz, computed from the tick (no accumulated float noise in joins on t).
std::string framesCsv(const Session& session);
/// framesCsv's units sidecar: column,unit,meaning, one row per column of framesCsv in its order.
std::string framesUnitsCsv(const Session& session);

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
  /// The t column from the tick: tick / physics_hz (0: the recorded t). framesCsv sets the session's.
  void setPhysicsHz(double hz) { physics_hz_ = hz; }
  /// The units sidecar of header()'s columns: column,unit,meaning (with its newline), after the scan.
  std::string units() const;

 private:
  struct Layout;
  std::unique_ptr<Layout> layout_;
  double scan_t_, row_t_;
  double physics_hz_ = 0.0;
};

/// The 0.975 quantile of Student's t with df degrees of freedom (df >= 1): the half-width of a 95 % interval
/// of a mean is studentT975(n - 1) sd / sqrt(n). Exact to 3 decimals for df <= 30 (a table), Cornish-Fisher
/// beyond (error < 1e-4).
double studentT975(std::size_t df);

}  // namespace pav::recordings

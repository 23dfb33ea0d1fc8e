// `pavtrainer analyze` and `export`: metrics per session and per condition,
// as a table, CSV and JSON; frames as wide CSV. Definitions: docs/metrics.md.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "haptics/stats.hpp"
#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/session/session.hpp"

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

/// A haptic cue statistic (haptics/stats.hpp) of a session flown with a cue law: undefined for one without.
struct CueMetricDef {
  const char* name;
  const char* unit;
  std::optional<double> (*get)(const haptics::CueStats&);
};

/// Every cue statistic, in column order: the columns after airspaceMetricDefs().
std::span<const CueMetricDef> cueMetricDefs();

struct AnalyzedSession {
  std::string path, participant, condition, status;
  Metrics metrics;
  bool assist = true;                                      // header: the assist correction was on
  std::optional<AirspaceMetrics> airspace = std::nullopt;  // a session with an airspace or traffic
  // The design's factors (docs/metrics.md, "Factors"): kept beside every row of every output.
  std::string assist_mode = "paper";      // header assist_mode: the scenario's assist.mode
  std::string haptics = "none";           // header haptics: the cue law flown ("none": no component)
  std::string task;                       // the scenario's name, or the lesson's (a lesson session)
  std::uint64_t seed = 0;                 // the world seed
  std::optional<std::uint64_t> position;  // a batch cell's place in the participant's order (0-based)
  std::optional<haptics::CueStats> cues;  // a session flown with a cue law
  std::optional<Tlx> tlx;                 // the NASA-TLX answered after it (tlx_* columns)
  std::optional<Sagat> sagat;             // the SAGAT probes asked during it (sagat_* columns)
  // When not empty: every column's value (analysisColumnValue order) as the study index holds it, standing
  // for metrics, airspace and cues (a report of a results folder reads no frames:
  // trainer/study/analyzed.hpp).
  std::vector<std::optional<double>> columns;
};

/// An AnalyzedSession's factors from its header (everything but the metrics, airspace and cues).
void setFactors(AnalyzedSession& a, const Session& header);

/// The columns of analyze's files: metricDefs(), airspaceMetricDefs(), cueMetricDefs(), then the NASA-TLX's
/// (tlx_raw, tlx_weighted, tlx_mental .. tlx_frustration: defined for a session with a tlx block; weighted
/// only when the pairs were asked), then the SAGAT's (sagat_score, sagat_obstacle, sagat_traffic, sagat_gate,
/// sagat_altitude: the share of a session's probe queries answered right, in [0, 1]; defined for a session
/// with a sagat block that asked them); a value is empty where undefined.
std::size_t analysisColumnCount();
const char* analysisColumnName(std::size_t k);
const char* analysisColumnUnit(std::size_t k);
std::optional<double> analysisColumnValue(std::size_t k, const AnalyzedSession& s);
/// The column's index by its name; analysisColumnCount() when there is none.
std::size_t analysisColumnIndex(const std::string& name);

/// The status and outcome of a session's recorded summary, read from the end of the file (no frame is
/// parsed); nullopt when the file does not end with a summary (a journal, a truncated file).
struct RecordedOutcome {
  std::string status, outcome;
};
std::optional<RecordedOutcome> readRecordedOutcome(const std::string& path);

/// Mean and sample standard deviation (n - 1) per column (analysisColumnName) over the sessions of one
/// condition; sessions where a metric is undefined are left out of that metric (n_defined says how many
/// remain).
struct ConditionStats {
  std::string condition;
  std::size_t n_sessions = 0;
  std::vector<std::size_t> n_defined;
  std::vector<std::optional<double>> mean, sd;
};

/// The conditions in order: those of `order` that some session has (an experiment's conditions[] order), then
/// the others in order of first appearance.
std::vector<std::string> conditionOrder(std::span<const AnalyzedSession> sessions,
                                        std::span<const std::string> order = {});

/// Per condition, in conditionOrder(sessions, order).
std::vector<ConditionStats> byCondition(std::span<const AnalyzedSession> sessions,
                                        std::span<const std::string> order = {});

/// The per-condition table: a row per metric defined in some session, a column per condition (mean +- sd and
/// n defined of N), so its width grows with the conditions, not the sessions; then one line per session.
std::string analysisTable(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);
/// The leading columns of a --long row for the session (without the trailing comma):
/// session,participant,condition,assist,assist_mode,haptics,task,seed,position.
std::string analysisLongLead(const AnalyzedSession& s);
/// Rows: one per session (kind "session"), then per condition "mean" and "sd" rows; empty cells for
/// undefined.
std::string analysisCsv(std::span<const AnalyzedSession> sessions, std::span<const ConditionStats> stats);
/// One row per session only (kind "session"): the wide table a model fits without filtering.
std::string analysisSessionsCsv(std::span<const AnalyzedSession> sessions);
/// Tidy: session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit, one
/// row per session and metric (value empty where undefined), sessions in the order given, columns in order.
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
  std::optional<double> df, p, d_z, p_holm;  // n - 1; two-sided p of t; mean_diff / sd_diff; Holm-adjusted p
};

/// Which pairs withinSubject compares (docs/studies.md, "The within-subject comparison").
struct ContrastSpec {
  /// "reference": each condition B against the reference A; "all": every pair, A before B in order.
  std::string mode = "reference";
  std::string reference;  // "reference" mode: A (empty: the first condition in order)
  /// Named contrasts (B, A), instead of mode when not empty.
  std::vector<std::pair<std::string, std::string>> named;
};

/// Parses "B-A" (condition names may hold '-': the split where both sides are conditions); throws
/// std::invalid_argument naming the text when none or more than one split names two of them.
std::pair<std::string, std::string> parseContrast(const std::string& text,
                                                  std::span<const std::string> conditions);

/// The comparisons of spec, metric-major in column order (metricDefs, airspace, cue statistics: metrics no
/// participant has in both conditions are left out), conditions in conditionOrder(sessions, order). Holm's
/// correction runs over the contrasts of one metric (the family: one question asked of several conditions).
/// Empty with fewer than two conditions.
std::vector<PairedComparison> withinSubject(std::span<const AnalyzedSession> sessions,
                                            std::span<const std::string> order = {},
                                            const ContrastSpec& spec = {});
/// The quantile of Student's t distribution with df degrees of freedom at probability p in (0, 1).
double studentTQuantile(double p, double df);
/// P(T <= t) for Student's t with df degrees of freedom.
double studentTCdf(double t, double df);
/// Holm's step-down adjustment of p-values (R's p.adjust(p, "holm")); undefined ones stay undefined and are
/// not counted in the family.
std::vector<std::optional<double>> holmAdjust(const std::vector<std::optional<double>>& p);
/// The exact (Garwood) 95 % interval of a Poisson mean from `total` events over n units: [qgamma(0.025,
/// total), qgamma(0.975, total + 1)] / n (R's poisson.test). Never below zero.
std::pair<double, double> poissonMeanCi95(double total, std::size_t n);

/// A floor (or ceiling) effect: a metric that cannot show a difference between conditions in these sessions.
struct SensitivityWarning {
  std::string metric;
  std::string kind;    // "constant", "no condition effect", "no participant effect"
  std::string detail;  // for people: the value, how many participants
};
/// The metrics (defined in at least two sessions) whose values do not vary at all, that are the same in every
/// condition for each participant, task and seed (the conditions cannot differ), or the same for every
/// participant in each condition.
std::vector<SensitivityWarning> sensitivityCheck(std::span<const AnalyzedSession> sessions);
/// The warnings as lines "warning: ..." ("" when none).
std::string sensitivityText(std::span<const SensitivityWarning> warnings);
/// The comparisons as a table (metrics with at least 2 participants), as tidy CSV
/// (metric,unit,condition_a,condition_b,n,mean_a,mean_b,mean_diff,sd_diff,se_diff,t_crit,ci_low,ci_high,t,df,
/// p,d_z,p_holm; empty cells where undefined) and as a JSON array of the same keys.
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

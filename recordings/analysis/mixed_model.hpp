// The study's mixed-effects model, fitted by R's lme4: the script written beside the tidy long CSV (`analyze
// DIR --model`), and its result read back. Per metric: value ~ condition (+ order position where it varies)
// with a random intercept per participant, and a random condition slope where the design has the data for it
// (docs/studies.md, "Mixed-effects model"). Pure text in and out; running Rscript is the caller's.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pav::recordings {

/// An R string literal that reads back as exactly these bytes: "...", with \\ \" \n \r \t escaped and every
/// other byte outside printable ASCII as \xHH (so no byte of a path or a name can end the literal or run
/// code). R strings cannot hold NUL: std::invalid_argument.
std::string rStringLiteral(std::string_view bytes);

struct MixedModelSpec {
  std::string long_csv;    ///< analyze --long's CSV (session, participant, condition, ..., metric, value)
  std::string result_csv;  ///< where the script writes one row per metric and fixed-effect term
  std::vector<std::string> conditions;  ///< the experiment's order; the first is the reference level
  std::vector<std::string> metrics;     ///< the metrics to fit, in this order
};

/// The R script: reads long_csv, fits each metric by maximum likelihood (lme4::lmer, REML = FALSE), and
/// writes result_csv (the columns of MixedModelRow). Prints each fit's summary to stdout.
std::string mixedModelScript(const MixedModelSpec& spec);

/// One fixed-effect term of one metric's model (or one metric's "not fitted" row, term empty).
struct MixedModelRow {
  std::string metric;
  std::string term;  ///< "condition<NAME>" (against the reference), "position", or "(Intercept)"
  std::optional<double> estimate, se, ci_low, ci_high;  ///< Wald 95 % interval
  std::optional<double> lrt_chisq, lrt_df,
      lrt_p;  ///< the condition factor's likelihood-ratio test (whole metric)
  long n_obs = 0, n_participants = 0;
  std::string random;  ///< "intercept", "intercept+slope", or "" (not fitted)
  bool singular = false;
  std::string note;  ///< why not fitted, or why the slope was dropped
};

/// Reads the script's result_csv. Throws ConfigError naming the file, the line and the field on a malformed
/// one.
std::vector<MixedModelRow> readMixedModelCsv(const std::string& path);

/// The records of a CSV text (RFC 4180: quoted fields may hold commas, doubled quotes and line breaks; CRLF
/// or LF between records). Throws std::invalid_argument on an unterminated quote.
std::vector<std::vector<std::string>> csvRecords(std::string_view text);

}  // namespace pav::recordings

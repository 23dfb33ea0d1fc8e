#include "recordings/analysis/mixed_model.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/escape.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::recordings {

std::string rStringLiteral(std::string_view bytes) {
  if (bytes.find('\0') != std::string_view::npos)
    throw std::invalid_argument("an R string cannot hold a NUL byte");
  std::string out = "\"";
  for (const char ch : bytes) {
    if (core::appendBackslashEscape(ch, out)) continue;
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(ch);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out + "\"";
}

namespace {

std::string rVector(const std::vector<std::string>& items) {
  std::string out = "c(";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + rStringLiteral(items[i]);
  return out + ")";
}

// The fit of one metric, as an R function over its rows x (a data frame of one metric). The random structure:
// a condition slope per participant where every participant has at least two sessions in every condition and
// there are more participants than conditions (else the slope's variance is not identified from the
// intercept's); a slope fit that is singular or fails falls back to the intercept alone, and says so.
constexpr const char* kFitFunction = R"R(
fit_metric <- function(m, x) {
  row <- function(term, est, se, lo, hi, lrt, random, singular, note) data.frame(
    metric = m, term = term, estimate = est, se = se, ci_low = lo, ci_high = hi,
    lrt_chisq = lrt[1], lrt_df = lrt[2], lrt_p = lrt[3], n_obs = nrow(x),
    n_participants = length(unique(x$participant)), random = random, singular = singular, note = note,
    stringsAsFactors = FALSE)
  none <- function(note) row("", NA, NA, NA, NA, c(NA, NA, NA), "", FALSE, note)
  x$condition <- factor(x$condition, levels = condition_levels[condition_levels %in% unique(x$condition)])
  x$participant <- factor(x$participant)
  if (nlevels(x$condition) < 2) return(none("fewer than two conditions with a value"))
  if (nlevels(x$participant) < 2) return(none("fewer than two participants with a value"))
  if (isTRUE(all.equal(min(x$value), max(x$value)))) return(none("no variance: every value is the same"))
  with_position <- length(unique(x$position[!is.na(x$position)])) > 1 && !any(is.na(x$position))
  fixed <- if (with_position) "value ~ condition + position" else "value ~ condition"
  null_fixed <- if (with_position) "value ~ position" else "value ~ 1"
  cells <- table(x$participant, x$condition)
  slopes <- min(cells) >= 2 && nlevels(x$participant) > nlevels(x$condition)
  fit <- function(f, random) suppressWarnings(suppressMessages(
    lme4::lmer(as.formula(paste(f, "+", random)), data = x, REML = FALSE)))
  note <- ""
  random <- "intercept"
  m1 <- NULL
  if (slopes) {
    m1 <- tryCatch(fit(fixed, "(1 + condition | participant)"), error = function(e) NULL)
    if (is.null(m1) || lme4::isSingular(m1)) {
      note <- "the condition slope was dropped (singular or failed fit)"
      m1 <- NULL
    } else {
      random <- "intercept+slope"
    }
  } else {
    note <- "random intercept only: the design has too few sessions per participant and condition for a slope"
  }
  if (is.null(m1)) m1 <- tryCatch(fit(fixed, "(1 | participant)"), error = function(e) NULL)
  if (is.null(m1)) return(none("lmer failed"))
  rand0 <- if (random == "intercept+slope") "(1 + condition | participant)" else "(1 | participant)"
  m0 <- tryCatch(fit(null_fixed, rand0), error = function(e) NULL)
  lrt <- c(NA, NA, NA)
  if (!is.null(m0)) {
    a <- anova(m0, m1)
    lrt <- c(a$Chisq[2], a$Df[2], a[["Pr(>Chisq)"]][2])
  }
  # Residual degrees of freedom left after the fixed effects and one variance per participant: none or one and
  # the model reproduces the data, with intervals that say nothing (a pilot-sized design).
  if (nrow(x) - length(lme4::fixef(m1)) - nlevels(x$participant) <= 1)
    note <- paste(c(note[note != ""], "saturated: too few sessions for this model; the intervals are not meaningful"), collapse = "; ")
  cat("\n==== ", m, " (", random, ")\n", sep = "")
  print(summary(m1))
  co <- summary(m1)$coefficients
  ci <- suppressMessages(confint(m1, method = "Wald", parm = "beta_"))
  out <- NULL
  for (term in rownames(co))
    out <- rbind(out, row(term, co[term, "Estimate"], co[term, "Std. Error"], ci[term, 1], ci[term, 2], lrt,
                          random, lme4::isSingular(m1), note))
  out
}
)R";

}  // namespace

std::string mixedModelScript(const MixedModelSpec& spec) {
  std::string s =
      "# Written by pavtrainer analyze --model: a linear mixed model per metric, fitted by lme4 (maximum\n"
      "# likelihood). Rerun it with: Rscript THIS_FILE. docs/studies.md, \"Mixed-effects model\".\n"
      "suppressPackageStartupMessages(library(lme4))\n"
      "options(digits = 17, width = 120)\n";
  s += "d <- read.csv(" + rStringLiteral(spec.long_csv) +
       ", stringsAsFactors = FALSE, na.strings = \"\", colClasses = c(participant = \"character\", condition "
       "= "
       "\"character\", metric = \"character\"))\n";
  s += "condition_levels <- " + rVector(spec.conditions) + "\n";
  s += "metrics <- " + rVector(spec.metrics) + "\n";
  s += kFitFunction;
  s += "result <- NULL\n"
       "for (m in metrics) {\n"
       "  x <- d[d$metric == m & !is.na(d$value) & d$condition %in% condition_levels, ]\n"
       "  result <- rbind(result, fit_metric(m, x))\n"
       "}\n";
  s += "write.csv(result, " + rStringLiteral(spec.result_csv) + ", row.names = FALSE, na = \"\")\n";
  return s;
}

std::vector<std::vector<std::string>> csvRecords(std::string_view text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') {
        field.push_back(c);
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else {
        quoted = false;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      record.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        record.push_back(std::move(field));
        records.push_back(std::move(record));
      }
      field.clear();
      record.clear();
      any = false;
    } else {
      field.push_back(c);
      any = true;
    }
  }
  if (quoted) throw std::invalid_argument("an unterminated quoted field");
  if (any || !field.empty()) {
    record.push_back(std::move(field));
    records.push_back(std::move(record));
  }
  return records;
}

namespace {

std::optional<double> number(const std::string& path, std::size_t line, const std::string& name,
                             const std::string& v) {
  if (v.empty() || v == "NA") return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0')
    throw ConfigError(path, "line " + std::to_string(line) + " " + name, v, "not a number");
  return x;
}

}  // namespace

std::vector<MixedModelRow> readMixedModelCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "", "cannot open the model's result (did Rscript run?)");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::vector<std::string>> records;
  try {
    records = csvRecords(text.str());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path, "", "", e.what());
  }
  static const std::vector<std::string> kColumns = {
      "metric", "term",  "estimate",       "se",     "ci_low",   "ci_high", "lrt_chisq", "lrt_df",
      "lrt_p",  "n_obs", "n_participants", "random", "singular", "note"};
  if (records.empty() || records[0] != kColumns)
    throw ConfigError(path, "header",
                      records.empty()      ? ""
                      : records[0].empty() ? ""
                                           : records[0][0],
                      "not the columns mixedModelScript writes");
  std::vector<MixedModelRow> rows;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const auto& r = records[i];
    const std::size_t line = i + 1;
    if (r.size() != kColumns.size())
      throw ConfigError(path, "line " + std::to_string(line), std::to_string(r.size()) + " fields",
                        "expected " + std::to_string(kColumns.size()));
    MixedModelRow m;
    m.metric = r[0];
    m.term = r[1];
    m.estimate = number(path, line, "estimate", r[2]);
    m.se = number(path, line, "se", r[3]);
    m.ci_low = number(path, line, "ci_low", r[4]);
    m.ci_high = number(path, line, "ci_high", r[5]);
    m.lrt_chisq = number(path, line, "lrt_chisq", r[6]);
    m.lrt_df = number(path, line, "lrt_df", r[7]);
    m.lrt_p = number(path, line, "lrt_p", r[8]);
    m.n_obs = static_cast<long>(number(path, line, "n_obs", r[9]).value_or(0));
    m.n_participants = static_cast<long>(number(path, line, "n_participants", r[10]).value_or(0));
    m.random = r[11];
    m.singular = r[12] == "TRUE";
    m.note = r[13];
    rows.push_back(std::move(m));
  }
  return rows;
}

}  // namespace pav::recordings

// pavtrainer analyze, export: human-factors metrics per session and per condition; frames as a wide CSV.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/mixed_model.hpp"
#include "recordings/analysis/session_analysis.hpp"
#include "recordings/analysis/tables.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/export/mcap_export.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/index.hpp"
#include "trainer/study/lessons.hpp"
#include "trainer/study/pool.hpp"
#include "trainer/study/study.hpp"

extern char** environ;

namespace pav::cli {
namespace {

// A file a command writes: its option declared once, for the command line and for the output checks.
struct OutputOption {
  const char* flag;
  std::string* path;
  const char* help;
};

void addOutputs(CLI::App* c, const std::vector<OutputOption>& outputs) {
  for (const auto& x : outputs) c->add_option(x.flag, *x.path, x.help);
}

std::vector<recordings::OutputFile> derivedOutputs(const std::vector<OutputOption>& outputs) {
  std::vector<recordings::OutputFile> files;
  for (const auto& x : outputs) files.push_back({x.flag, *x.path, recordings::OutputKind::kDerived});
  return files;
}

struct AnalyzeOptions {
  std::vector<std::string> paths;
  std::string csv, json, long_csv, summary_csv, paired_csv;
  bool model = false;  // --model: the mixed-effects model (recordings/analysis/mixed_model.hpp)
  double clearance_m = 1.0;
  bool skip_invalid = false;  // warn about a file that is not a readable session and go on
  std::string contrasts = "reference",
              reference;              // docs/studies.md: which pairs the paired analysis compares
  std::vector<std::string> contrast;  // named contrasts B-A
  std::vector<OutputOption> outputs() {
    return {
        {"--csv", &csv, "write one row per session as CSV (wide: a column per metric)"},
        {"--json", &json, "write the table as JSON"},
        {"--long", &long_csv,
         "tidy CSV: "
         "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit"},
        {"--summary-csv", &summary_csv, "per condition and metric: n_defined, n_sessions, mean, sd (CSV)"},
        {"--paired-csv", &paired_csv,
         "within-subject comparisons: per metric and pair of conditions, the paired difference and its 95 % "
         "CI"}};
  }
};

// What the study index (DIR/study.sqlite) says of the cells that are not done: failed ones with their error,
// running ones (or killed while running), and cells with no row (never started).
void printIndexStatus(const std::string& dir, std::size_t cells) {
  const auto db = std::filesystem::path(dir) / "study.sqlite";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db, ec)) {
    std::printf("index        none (%s): the cells' statuses are unknown\n", db.string().c_str());
    return;
  }
  std::vector<study::CellRow> rows;
  try {
    rows = study::StudyIndex::readCells(db.string());
  } catch (const std::exception& e) {
    std::printf("index        unreadable: %s\n", e.what());
    return;
  }
  std::size_t done = 0, failed = 0, running = 0;
  for (const auto& r : rows) {
    if (r.status == "done") ++done;
    if (r.status == "failed") ++failed;
    if (r.status == "running") ++running;
  }
  const std::size_t never = cells > rows.size() ? cells - rows.size() : 0;
  std::printf("index        %zu done, %zu failed, %zu running or interrupted, %zu never started\n", done,
              failed, running, never);
  std::size_t listed = 0;
  for (const auto& r : rows) {
    if (r.status == "done" || listed >= 20) continue;
    ++listed;
    std::printf("  cell %lld %s: %s, %s, %s%s%s\n", static_cast<long long>(r.cell), r.status.c_str(),
                r.participant.c_str(), r.condition.c_str(),
                (r.lesson.empty() ? r.scenario : r.lesson).c_str(), r.error.empty() ? "" : ": ",
                r.error.substr(0, 160).c_str());
  }
}

// A safety results folder (pavtrainer batch --suite safety): the suite's table from its cells' results, the
// same text `pavtrainer safety` prints for the same count, seed and mode.
int analyzeSafetyFolder(const AnalyzeOptions& o, const std::string& dir, const recordings::StudyFolder& f) {
  checkFiles({}, {{"--csv", o.csv, recordings::OutputKind::kDerived},
                  {"--json", o.json, recordings::OutputKind::kDerived}});
  const auto conds = safety::conditions(f.mode, f.ablation, f.pilot);
  std::vector<safety::RunResult> results;
  std::size_t missing = 0;
  for (std::size_t i = 0; i < f.cells; ++i) {
    const std::string rel = study::cellPath(study::StudyKind::kSafety, i);
    std::ifstream in(std::filesystem::path(dir) / rel);
    std::string hash, line;
    if (!in || !std::getline(in, hash) || !std::getline(in, line)) {
      ++missing;
      continue;
    }
    try {
      results.push_back(safety::parseResultLine(line));
    } catch (const std::exception& e) {
      throw recordings::ConfigError((std::filesystem::path(dir) / rel).string(), "line 2", line.substr(0, 60),
                                    std::string("is not a safety result: ") + e.what());
    }
  }
  if (missing > 0) {
    throw recordings::ConfigError(
        dir, "safety/", std::to_string(missing) + " of " + std::to_string(f.cells) + " cells",
        "have no result yet: run them (pavtrainer batch --suite safety ... --jobs N) first");
  }
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) {
    return a.index != b.index ? a.index < b.index : a.condition < b.condition;
  });
  const auto stats = safety::summarise(results, conds);
  std::fputs(safety::tableText(stats, f.count, f.seed).c_str(), stdout);
  std::fputs(safety::pairedTableText(safety::pairedCollisions(results, conds)).c_str(), stdout);
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, safety::csvText(stats));
  if (!o.json.empty())
    recordings::writeFileAtomically(o.json, safety::jsonText(stats, results, conds, f.count, f.seed));
  return 0;
}

// The sessions analyze reads: the files given, and the cells of the results folders given, in cell order.
struct Inputs {
  std::vector<std::string> paths;
  std::vector<std::string> order;  // the experiments' conditions[] (a results folder's)
  // The cells the study index holds whole (study::analyzedFromIndex): not read frame by frame.
  std::map<std::string, std::pair<study::CellRow, std::map<std::string, std::optional<double>>>> indexed;
};

// A results folder of pavtrainer batch stands for its cells' sessions, in cell order (docs/studies.md).
void addStudyFolder(const std::string& p, const recordings::StudyFolder& f, Inputs& in) {
  for (const auto& c : f.conditions)
    if (std::find(in.order.begin(), in.order.end(), c) == in.order.end()) in.order.push_back(c);
  const auto index = study::IndexedCells::read(p);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < f.cells; ++i) {
    const std::string rel = study::existingCellPath(p, study::StudyKind::kExperiment, i);  // either format
    const auto path = (std::filesystem::path(p) / rel).string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      ++missing;
      continue;
    }
    in.paths.push_back(path);
    if (const auto r = index.rows.find(rel); r != index.rows.end())
      if (const auto c = index.columns.find(r->second.cell); c != index.columns.end())
        in.indexed.emplace(path, std::make_pair(r->second, c->second));
  }
  std::printf("study        %s (%s): %zu of %zu cells flown%s\n", f.name.c_str(), p.c_str(),
              f.cells - missing, f.cells, missing ? " (the rest are left out)" : "");
  printIndexStatus(p, f.cells);
}

void checkAnalyzeFiles(AnalyzeOptions& o) {
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const auto& p : o.paths) inputs.emplace_back("sessions", p);
  checkFiles(inputs, derivedOutputs(o.outputs()));
  if (!(std::isfinite(o.clearance_m) && o.clearance_m > 0)) {
    throw recordings::ConfigError("(command line)", "--clearance", std::to_string(o.clearance_m),
                                  "must be > 0 m");
  }
}

// What the sessions gave, kept instead of the sessions (analyze holds no frames).
struct Collected {
  std::vector<recordings::AnalyzedSession> sessions;
  std::size_t skipped = 0;
  std::vector<recordings::SessionCueStats> cues;  // haptic cue statistics of the sessions flown with a law
  std::vector<std::pair<std::string, recordings::AirspaceMetrics>> airspace;
  std::vector<study::LessonOutcome> lessons;  // the lesson sessions' results (docs/studies.md#lessons)
  std::vector<std::string> lesson_leads;      // their --long rows' leading columns
  std::size_t n_indexed = 0;                  // sessions whose columns came from the study index
};

// One session, from the study index when it holds it (its columns were computed with the default
// --clearance: only then can it stand for the frames), else from its frames.
recordings::AnalyzedFile analyzeOne(const AnalyzeOptions& o, const Inputs& in, const std::string& p,
                                    bool& from_index) {
  std::optional<recordings::AnalyzedFile> indexed;
  if (const auto it = in.indexed.find(p);
      it != in.indexed.end() && o.clearance_m == recordings::MetricsOptions{}.clearance_threshold_m)
    indexed = study::analyzedFromIndex(p, it->second.first, it->second.second);
  from_index = indexed.has_value();
  if (indexed) return std::move(*indexed);
  recordings::MetricsOptions options;
  options.clearance_threshold_m = o.clearance_m;
  return study::analyzeSessionFile(p, options);
}

void keep(recordings::AnalyzedFile r, const std::string& p, Collected& c) {
  const auto& a = r.a;
  if (a.airspace) c.airspace.emplace_back(p, *a.airspace);
  if (a.cues) c.cues.push_back({p, haptics::lawName(r.header.scenario.haptics.law), *a.cues});
  if (r.lesson) {
    c.lessons.push_back({p, a.participant, a.condition, r.lesson->name, r.lesson->passed, r.lesson->score,
                         r.lesson->max_score});
    c.lesson_leads.push_back(recordings::analysisLongLead(a));
  }
  c.sessions.push_back(std::move(r.a));
}

Collected collect(const AnalyzeOptions& o, const Inputs& in) {
  Collected c;
  for (const auto& p : in.paths) {
    try {
      bool from_index = false;
      auto r = analyzeOne(o, in, p, from_index);
      c.n_indexed += from_index ? 1 : 0;
      keep(std::move(r), p, c);
    } catch (const recordings::ConfigError& e) {
      if (!o.skip_invalid) throw;  // names the file: exit 2, nothing written
      ++c.skipped;
      std::fprintf(stderr, "pavtrainer: warning: skipped %s: %s\n", p.c_str(), e.what());
    }
  }
  if (c.sessions.empty()) {
    throw recordings::ConfigError("(command line)", "sessions", std::to_string(in.paths.size()) + " files",
                                  "none is a readable session (all skipped)");
  }
  return c;
}

std::vector<recordings::PairedComparison> pairedOf(const AnalyzeOptions& o, const Collected& c,
                                                   const std::vector<std::string>& order) {
  recordings::ContrastSpec spec;
  spec.mode = o.contrasts;
  spec.reference = o.reference;
  try {
    const auto conditions = recordings::conditionOrder(c.sessions, order);
    for (const auto& x : o.contrast) spec.named.push_back(recordings::parseContrast(x, conditions));
    return recordings::withinSubject(c.sessions, order, spec);
  } catch (const std::invalid_argument& e) {
    throw recordings::ConfigError("(command line)", o.contrast.empty() ? "--contrasts" : "--contrast",
                                  o.contrast.empty() ? o.contrasts : o.contrast.front(), e.what());
  }
}

struct Results {
  std::vector<recordings::ConditionStats> stats;
  std::vector<recordings::PairedComparison> paired;
  std::vector<study::LessonStats> lessons;
};

void printResults(const Collected& c, const Results& r, std::size_t inputs) {
  std::fputs(recordings::analysisTable(c.sessions, r.stats).c_str(), stdout);
  std::fputs(recordings::pairedTable(r.paired).c_str(), stdout);
  std::fputs(recordings::sensitivityText(recordings::sensitivityCheck(c.sessions)).c_str(), stdout);
  std::fputs(recordings::cueStatsTable(c.cues).c_str(), stdout);
  std::fputs(recordings::airspaceTable(c.airspace).c_str(), stdout);
  if (c.n_indexed > 0)
    std::printf(
        "\n%zu sessions from the study index (no frame read): their airspace and cue columns are in the "
        "table "
        "above, --csv and --long; per-session lines only for the %zu read from their frames\n",
        c.n_indexed, c.sessions.size() - c.n_indexed);
  std::fputs(study::lessonTable(r.lessons).c_str(), stdout);
  if (c.skipped > 0) std::printf("skipped %zu of %zu files (--skip-invalid)\n", c.skipped, inputs);
}

void writeResults(const AnalyzeOptions& o, const Collected& c, const Results& r) {
  // The wide CSV holds session rows only; the per-condition mean and sd are in --summary-csv.
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, recordings::analysisSessionsCsv(c.sessions));
  if (!o.json.empty()) {
    std::string json = recordings::analysisJson(c.sessions, r.stats, r.paired);
    if (!r.lessons.empty()) {  // one more key: per condition and lesson, the pass rate and points
      const auto end = json.rfind('}');
      json.insert(end, ",\"lessons\":" + study::lessonStatsJson(r.lessons));
    }
    recordings::writeFileAtomically(o.json, json);
  }
  if (!o.long_csv.empty())
    recordings::writeFileAtomically(o.long_csv, recordings::analysisLongCsv(c.sessions) +
                                                    study::lessonLongRows(c.lessons, c.lesson_leads));
  if (!o.summary_csv.empty())
    recordings::writeFileAtomically(o.summary_csv, recordings::analysisSummaryCsv(r.stats));
  if (!o.paired_csv.empty()) recordings::writeFileAtomically(o.paired_csv, recordings::pairedCsv(r.paired));
}

// --model: the long CSV and the R script beside it (FOLDER/model/ of the one results folder given, else
// ./model/), run by Rscript where it is installed; the fixed effects printed (docs/studies.md).
void fitModel(const Collected& c, const std::vector<std::string>& order, const std::string& folder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(folder.empty() ? "." : folder) / "model";
  fs::create_directories(dir);
  recordings::MixedModelSpec spec;
  spec.long_csv = (dir / "long.csv").string();
  spec.result_csv = (dir / "model.csv").string();
  spec.conditions = order;
  if (spec.conditions.empty())
    for (const auto& s : c.sessions)
      if (std::find(spec.conditions.begin(), spec.conditions.end(), s.condition) == spec.conditions.end())
        spec.conditions.push_back(s.condition);
  for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k)
    spec.metrics.push_back(recordings::analysisColumnName(k));
  recordings::writeFileAtomically(spec.long_csv, recordings::analysisLongCsv(c.sessions));
  const std::string script = (dir / "model.R").string();
  recordings::writeFileAtomically(script, recordings::mixedModelScript(spec));
  std::filesystem::remove(spec.result_csv);
  const int rc = study::runProgram({"Rscript", script}, (dir / "model.txt").string());
  if (rc == -1) {
    std::printf("\nmixed model: Rscript not found; the script is %s (run: Rscript %s, with R's lme4)\n",
                script.c_str(), script.c_str());
    return;
  }
  if (rc != 0)
    throw recordings::ConfigError(script, "Rscript", "exit " + std::to_string(rc),
                                  "the model did not run: see " + (dir / "model.txt").string());
  std::printf(
      "\nmixed model (lme4, ML): value ~ condition [+ position] + (1 [+ condition] | participant); "
      "%s\n%-26s %-28s %11s %23s %9s %s\n",
      spec.result_csv.c_str(), "metric", "term", "estimate", "95 % Wald CI", "LRT p", "random");
  for (const auto& r : recordings::readMixedModelCsv(spec.result_csv)) {
    if (r.term.empty()) {
      std::printf("%-26s %s\n", r.metric.c_str(), r.note.c_str());
      continue;
    }
    if (r.term == "(Intercept)") continue;
    const bool condition = r.term.rfind("condition", 0) == 0;  // the LRT and the note: the condition's
    char p[32] = "";
    if (condition && r.lrt_p) std::snprintf(p, sizeof p, "%.3g", *r.lrt_p);
    std::printf("%-26s %-28s %11.4g [%10.4g, %10.4g] %9s %s%s%s\n", r.metric.c_str(), r.term.c_str(),
                r.estimate.value_or(NAN), r.ci_low.value_or(NAN), r.ci_high.value_or(NAN), p,
                r.random.c_str(), condition && !r.note.empty() ? " - " : "", condition ? r.note.c_str() : "");
  }
}

int analyze(AnalyzeOptions o) {
  Inputs in;
  std::string study_folder;  // --model's home: the results folder, where exactly one is given
  for (const auto& p : o.paths) {
    if (recordings::isStudyFolder(p)) study_folder = o.paths.size() == 1 ? p : "";
    if (!recordings::isStudyFolder(p)) {
      in.paths.push_back(p);
      continue;
    }
    const auto f = recordings::readStudyFolder(p);
    if (f.kind == "safety") {
      if (o.paths.size() != 1)
        throw recordings::ConfigError("(command line)", "sessions", p,
                                      "a safety results folder is analysed alone");
      return analyzeSafetyFolder(o, p, f);
    }
    addStudyFolder(p, f, in);
  }
  o.paths = in.paths;
  checkAnalyzeFiles(o);
  const Collected c = collect(o, in);
  Results r;
  r.stats = recordings::byCondition(c.sessions, in.order);
  r.paired = pairedOf(o, c, in.order);
  r.lessons = study::lessonStats(c.lessons);
  printResults(c, r, o.paths.size());
  writeResults(o, c, r);
  if (o.model) fitModel(c, in.order, study_folder);
  return 0;
}

// The frames of a session into the export, one at a time.
class ExportPass final : public recordings::SessionVisitor {
 public:
  ExportPass(recordings::FramesCsv& csv, recordings::AtomicFileWriter* out) : csv_(csv), out_(out) {}
  void header(const recordings::Session& s) override {
    csv_.setPhysicsHz(s.scenario.physics_hz);  // t from the tick
    if (out_) out_->write(csv_.header());
  }
  void frame(const recordings::Frame& f) override {
    ++frames;
    if (!out_) {
      csv_.scan(f);
      return;
    }
    rows += csv_.row(f, buffer_);
    if (buffer_.size() >= (1u << 20)) flush();
  }
  void event(const recordings::Event&) override {}
  void flush() {
    out_->write(buffer_);
    buffer_.clear();
  }
  std::size_t frames = 0, rows = 0;

 private:
  recordings::FramesCsv& csv_;
  recordings::AtomicFileWriter* out_;
  std::string buffer_;
};

// Two passes over the file, one frame in memory at a time: the columns (optional fields, component fields)
// depend on every frame, the rows follow. The CSV appears atomically once both passes read the whole file.
struct ExportOptions {
  std::string path, csv, units, mcap, compression = "zstd";
  std::vector<OutputOption> outputs() {
    return {{"--csv", &csv, "CSV to write"},
            {"--units", &units, "also write the units sidecar: column,unit,meaning (CSV)"},
            {"--mcap", &mcap, "MCAP to write (docs/mcap.md)"}};
  }
};

int exportCsv(const std::string& path, const std::string& csv, const std::string& units) {
  recordings::FramesCsv columns;
  ExportPass scan(columns, nullptr);
  recordings::readSession(path, scan);
  recordings::AtomicFileWriter out(csv);
  ExportPass write(columns, &out);
  recordings::readSession(path, write);
  write.flush();
  if (write.frames != scan.frames) {
    throw std::runtime_error(path + ": changed while it was exported (" + std::to_string(scan.frames) +
                             " frames, then " + std::to_string(write.frames) + ")");
  }
  out.commit();
  if (!units.empty()) recordings::writeFileAtomically(units, columns.units());
  std::printf("exported     %zu frames of %s -> %s\n", write.rows, path.c_str(), csv.c_str());
  if (!units.empty()) std::printf("units        %s\n", units.c_str());
  return 0;
}

int exportSession(ExportOptions& o) {
  if (o.csv.empty() && o.mcap.empty()) {
    throw recordings::ConfigError("(command line)", "export", o.path, "needs --csv FILE or --mcap FILE");
  }
  if (!o.units.empty() && o.csv.empty()) {
    throw recordings::ConfigError("(command line)", "--units", o.units, "goes with --csv");
  }
  trainer::McapOptions mcap_options;
  try {
    mcap_options.compression = mcap::compressionFromName(o.compression);
  } catch (const std::invalid_argument& e) {
    throw recordings::ConfigError("(command line)", "--mcap-compression", o.compression, e.what());
  }
  checkFiles({{"session", o.path}}, derivedOutputs(o.outputs()));
  if (!o.csv.empty()) exportCsv(o.path, o.csv, o.units);
  if (!o.mcap.empty()) {
    const auto r = trainer::exportMcap(o.path, o.mcap, mcap_options);
    std::printf(
        "exported     %zu frames and %zu events of %s -> %s (MCAP, %s: %llu messages in %u chunks, %.1f "
        "MB)\n",
        r.frames, r.events, o.path.c_str(), o.mcap.c_str(), o.compression.c_str(),
        static_cast<unsigned long long>(r.messages), r.chunks, static_cast<double>(r.bytes) / 1e6);
  }
  return 0;
}

}  // namespace

Command addAnalyzeCommand(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* c = app.add_subcommand("analyze", "human-factors metrics per session and per condition");
  c->add_option("sessions", o->paths, "session JSON files, or results folders of pavtrainer batch")
      ->required();
  addOutputs(c, o->outputs());
  c->add_flag("--skip-invalid", o->skip_invalid,
              "warn about files that are not readable sessions and go on (default: the first is an error)");
  c->add_option("--clearance", o->clearance_m, "threshold of 'time below clearance' [m] (default 1)");
  c->add_option("--contrasts", o->contrasts,
                "paired comparisons: reference (each condition against --reference; default) or all (every "
                "pair)");
  c->add_option("--reference", o->reference,
                "the reference condition of --contrasts reference (default: the experiment's first)");
  c->add_option("--contrast", o->contrast, "a named contrast B-A (repeatable; replaces --contrasts)");
  c->add_flag(
      "--model", o->model,
      "a mixed-effects model per metric, fitted by R's lme4: writes DIR/model/ (long.csv, model.R) and "
      "runs Rscript when installed (docs/studies.md)");
  return {c, [o] { return analyze(*o); }};
}

Command addExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* c =
      app.add_subcommand("export", "a session as a wide CSV or as MCAP (Foxglove, Lichtblick, PlotJuggler)");
  c->add_option("session", o->path, "session JSON")->required();
  addOutputs(c, o->outputs());
  c->add_option("--mcap-compression", o->compression,
                "the MCAP's chunk compression: zstd (default), lz4 or none");
  return {c, [o] { return exportSession(*o); }};
}

}  // namespace pav::cli

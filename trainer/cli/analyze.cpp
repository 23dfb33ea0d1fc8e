// pavtrainer analyze, export: human-factors metrics per session and per condition; frames as a wide CSV.
#include <algorithm>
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
#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/cli/common.hpp"
#include "trainer/export/mcap_export.hpp"
#include "trainer/safety/suite.hpp"
#include "trainer/session/haptics.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/index.hpp"
#include "trainer/study/lessons.hpp"

namespace pav::cli {
namespace {

struct AnalyzeOptions {
  std::vector<std::string> paths;
  std::string csv, json, long_csv, summary_csv, paired_csv;
  double clearance_m = 1.0;
  bool skip_invalid = false;  // warn about a file that is not a readable session and go on
  std::string contrasts = "reference",
              reference;              // docs/studies.md: which pairs the paired analysis compares
  std::vector<std::string> contrast;  // named contrasts B-A
};

// The airspace metrics (issue 12, recordings/analysis/airspace_metrics.hpp) of the sessions that have an
// airspace or traffic.
void printAirspace(const std::vector<std::pair<std::string, recordings::AirspaceMetrics>>& rows) {
  const auto opt = [](const std::optional<double>& v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v ? *v : std::nan(""));
    return v ? std::string(b) : std::string("-");
  };
  bool header = false;
  for (const auto& [p, m] : rows) {
    if (!header) {
      std::printf(
          "\nairspace: gates passed/in order/missed of all; airway deviation RMS/max (m), time outside (s), "
          "exits; geofence violations, time (s), depth (m); route efficiency, time/ideal (s); LoS count, "
          "time (s), min separation (m), max intrusion; conflicts\n");
      header = true;
    }
    std::printf(
        "%s: gates %d/%d/%d of %d; airway %s/%s m, %.1f s, %d exits; geofence %d, %.1f s, %.2f m; route %s, "
        "%s/%s s; LoS %d, %.1f s, %s m, %s; conflicts %d\n",
        p.c_str(), m.gates_passed, m.gates_in_order, m.gates_missed, m.gates,
        opt(m.airway_deviation_rms_m).c_str(), opt(m.airway_deviation_max_m).c_str(), m.time_outside_airway_s,
        m.airway_exits, m.geofence_violations, m.geofence_time_s, m.geofence_max_depth_m,
        opt(m.route_efficiency).c_str(), opt(m.route_time_s).c_str(), opt(m.route_ideal_time_s).c_str(),
        m.los_count, m.los_time_s, opt(m.min_traffic_separation_m).c_str(), opt(m.max_intrusion).c_str(),
        m.conflicts);
  }
}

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
  const auto conds = safety::conditions(f.mode, f.ablation);
  std::vector<safety::RunResult> results;
  std::size_t missing = 0;
  for (std::size_t i = 0; i < f.cells; ++i) {
    char rel[64];
    std::snprintf(rel, sizeof rel, "safety/cell-%06zu.txt", i);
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
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, safety::csvText(stats));
  if (!o.json.empty())
    recordings::writeFileAtomically(o.json, safety::jsonText(stats, results, conds, f.count, f.seed));
  return 0;
}

int analyze(AnalyzeOptions o) {
  // A results folder of pavtrainer batch stands for its cells' sessions, in cell order (docs/studies.md).
  std::vector<std::string> paths, order;  // order: the experiment's conditions[] (a results folder's)
  std::map<std::string, std::pair<study::CellRow, std::map<std::string, std::optional<double>>>> indexed;
  for (const auto& p : o.paths) {
    if (!recordings::isStudyFolder(p)) {
      paths.push_back(p);
      continue;
    }
    const auto f = recordings::readStudyFolder(p);
    if (f.kind == "safety") {
      if (o.paths.size() != 1)
        throw recordings::ConfigError("(command line)", "sessions", p,
                                      "a safety results folder is analysed alone");
      return analyzeSafetyFolder(o, p, f);
    }
    for (const auto& c : f.conditions)
      if (std::find(order.begin(), order.end(), c) == order.end()) order.push_back(c);
    // The index's rows and columns: a cell it holds whole is not read frame by frame
    // (study::analyzedFromIndex).
    std::map<std::string, study::CellRow> rows;
    std::map<std::int64_t, std::map<std::string, std::optional<double>>> columns;
    try {
      const auto db = (std::filesystem::path(p) / "study.sqlite").string();
      std::error_code ec;
      if (std::filesystem::is_regular_file(db, ec)) {
        for (auto& r : study::StudyIndex::readCells(db)) rows[r.session] = r;
        columns = study::StudyIndex::readMetrics(db);
      }
    } catch (const std::exception&) {
      rows.clear();  // printIndexStatus says what is wrong with it
    }
    std::size_t missing = 0;
    for (std::size_t i = 0; i < f.cells; ++i) {
      char rel[64];
      std::snprintf(rel, sizeof rel, "sessions/cell-%06zu.json", i);
      const auto path = (std::filesystem::path(p) / rel).string();
      std::error_code ec;
      if (std::filesystem::is_regular_file(path, ec)) {
        paths.push_back(path);
        if (const auto r = rows.find(rel); r != rows.end())
          if (const auto c = columns.find(r->second.cell); c != columns.end())
            indexed.emplace(path, std::make_pair(r->second, c->second));
      } else {
        ++missing;
      }
    }
    std::printf("study        %s (%s): %zu of %zu cells flown%s\n", f.name.c_str(), p.c_str(),
                f.cells - missing, f.cells, missing ? " (the rest are left out)" : "");
    printIndexStatus(p, f.cells);
  }
  o.paths = paths;
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const auto& p : o.paths) inputs.emplace_back("sessions", p);
  checkFiles(inputs, {{"--csv", o.csv, recordings::OutputKind::kDerived},
                      {"--json", o.json, recordings::OutputKind::kDerived},
                      {"--long", o.long_csv, recordings::OutputKind::kDerived},
                      {"--summary-csv", o.summary_csv, recordings::OutputKind::kDerived},
                      {"--paired-csv", o.paired_csv, recordings::OutputKind::kDerived}});
  if (!(std::isfinite(o.clearance_m) && o.clearance_m > 0)) {
    throw recordings::ConfigError("(command line)", "--clearance", std::to_string(o.clearance_m),
                                  "must be > 0 m");
  }
  recordings::MetricsOptions options;
  options.clearance_threshold_m = o.clearance_m;
  std::vector<recordings::AnalyzedSession> sessions;
  std::size_t skipped = 0;
  std::vector<trainer::SessionCueStats> cues;  // haptic cue statistics of the sessions flown with a law
  std::vector<std::pair<std::string, recordings::AirspaceMetrics>> airspace;
  std::vector<study::LessonOutcome> lessons;  // the lesson sessions' results (docs/studies.md#lessons)
  std::vector<std::string> lesson_leads;      // their --long rows' leading columns
  std::size_t n_indexed = 0;                  // sessions whose columns came from the study index
  for (const auto& p : o.paths) {
    try {
      // The index's columns were computed with the default --clearance: only then can it stand for the
      // frames.
      std::optional<study::AnalyzedFile> from_index;
      if (const auto it = indexed.find(p);
          it != indexed.end() && o.clearance_m == recordings::MetricsOptions{}.clearance_threshold_m)
        from_index = study::analyzedFromIndex(p, it->second.first, it->second.second);
      n_indexed += from_index ? 1 : 0;
      auto r = from_index ? std::move(*from_index) : study::analyzeSessionFile(p, options);
      const auto& a = r.a;
      if (a.airspace) airspace.emplace_back(p, *a.airspace);
      if (a.cues) cues.push_back({p, haptics::lawName(r.header.scenario.haptics.law), *a.cues});
      if (r.lesson) {
        lessons.push_back({p, a.participant, a.condition, r.lesson->name, r.lesson->passed, r.lesson->score,
                           r.lesson->max_score});
        lesson_leads.push_back(recordings::analysisLongLead(a));
      }
      sessions.push_back(std::move(r.a));
    } catch (const recordings::ConfigError& e) {
      if (!o.skip_invalid) throw;  // names the file: exit 2, nothing written
      ++skipped;
      std::fprintf(stderr, "pavtrainer: warning: skipped %s: %s\n", p.c_str(), e.what());
    }
  }
  if (sessions.empty()) {
    throw recordings::ConfigError("(command line)", "sessions", std::to_string(o.paths.size()) + " files",
                                  "none is a readable session (all skipped)");
  }
  const auto stats = recordings::byCondition(sessions, order);
  recordings::ContrastSpec spec;
  spec.mode = o.contrasts;
  spec.reference = o.reference;
  std::vector<recordings::PairedComparison> paired;
  try {
    const auto conditions = recordings::conditionOrder(sessions, order);
    for (const auto& c : o.contrast) spec.named.push_back(recordings::parseContrast(c, conditions));
    paired = recordings::withinSubject(sessions, order, spec);
  } catch (const std::invalid_argument& e) {
    throw recordings::ConfigError("(command line)", o.contrast.empty() ? "--contrasts" : "--contrast",
                                  o.contrast.empty() ? o.contrasts : o.contrast.front(), e.what());
  }
  std::fputs(recordings::analysisTable(sessions, stats).c_str(), stdout);
  std::fputs(recordings::pairedTable(paired).c_str(), stdout);
  std::fputs(recordings::sensitivityText(recordings::sensitivityCheck(sessions)).c_str(), stdout);
  std::fputs(trainer::cueStatsTable(cues).c_str(), stdout);
  printAirspace(airspace);
  if (n_indexed > 0)
    std::printf(
        "\n%zu sessions from the study index (no frame read): their airspace and cue columns are in the "
        "table "
        "above, --csv and --long; per-session lines only for the %zu read from their frames\n",
        n_indexed, sessions.size() - n_indexed);
  const auto lesson_stats = study::lessonStats(lessons);
  std::fputs(study::lessonTable(lesson_stats).c_str(), stdout);
  if (skipped > 0) std::printf("skipped %zu of %zu files (--skip-invalid)\n", skipped, o.paths.size());
  // The wide CSV holds session rows only; the per-condition mean and sd are in --summary-csv.
  if (!o.csv.empty()) recordings::writeFileAtomically(o.csv, recordings::analysisSessionsCsv(sessions));
  if (!o.json.empty()) {
    std::string json = recordings::analysisJson(sessions, stats, paired);
    if (!lesson_stats.empty()) {  // one more key: per condition and lesson, the pass rate and points
      const auto end = json.rfind('}');
      json.insert(end, ",\"lessons\":" + study::lessonStatsJson(lesson_stats));
    }
    recordings::writeFileAtomically(o.json, json);
  }
  if (!o.long_csv.empty())
    recordings::writeFileAtomically(
        o.long_csv, recordings::analysisLongCsv(sessions) + study::lessonLongRows(lessons, lesson_leads));
  if (!o.summary_csv.empty())
    recordings::writeFileAtomically(o.summary_csv, recordings::analysisSummaryCsv(stats));
  if (!o.paired_csv.empty()) recordings::writeFileAtomically(o.paired_csv, recordings::pairedCsv(paired));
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

int exportSession(const ExportOptions& o) {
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
  checkFiles({{"session", o.path}}, {{"--csv", o.csv, recordings::OutputKind::kDerived},
                                     {"--units", o.units, recordings::OutputKind::kDerived},
                                     {"--mcap", o.mcap, recordings::OutputKind::kDerived}});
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
  c->add_option(
      "--paired-csv", o->paired_csv,
      "within-subject comparisons: per metric and pair of conditions, the paired difference and its 95 % CI");
  c->add_option("--csv", o->csv, "write one row per session as CSV (wide: a column per metric)");
  c->add_option(
      "--long", o->long_csv,
      "tidy CSV: "
      "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit");
  c->add_option("--summary-csv", o->summary_csv,
                "per condition and metric: n_defined, n_sessions, mean, sd (CSV)");
  c->add_flag("--skip-invalid", o->skip_invalid,
              "warn about files that are not readable sessions and go on (default: the first is an error)");
  c->add_option("--json", o->json, "write the table as JSON");
  c->add_option("--clearance", o->clearance_m, "threshold of 'time below clearance' [m] (default 1)");
  c->add_option("--contrasts", o->contrasts,
                "paired comparisons: reference (each condition against --reference; default) or all (every "
                "pair)");
  c->add_option("--reference", o->reference,
                "the reference condition of --contrasts reference (default: the experiment's first)");
  c->add_option("--contrast", o->contrast, "a named contrast B-A (repeatable; replaces --contrasts)");
  return {c, [o] { return analyze(*o); }};
}

Command addExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* c =
      app.add_subcommand("export", "a session as a wide CSV or as MCAP (Foxglove, Lichtblick, PlotJuggler)");
  c->add_option("session", o->path, "session JSON")->required();
  c->add_option("--csv", o->csv, "CSV to write");
  c->add_option("--units", o->units, "also write the units sidecar: column,unit,meaning (CSV)");
  c->add_option("--mcap", o->mcap, "MCAP to write (docs/mcap.md)");
  c->add_option("--mcap-compression", o->compression,
                "the MCAP's chunk compression: zstd (default), lz4 or none");
  return {c, [o] { return exportSession(*o); }};
}

}  // namespace pav::cli

#include "trainer/study/cells.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "recordings/analysis/analysis.hpp"
#include "recordings/analysis/session_read.hpp"
#include "recordings/json/study_file.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/output_policy.hpp"
#include "trainer/study/analyzed.hpp"
#include "trainer/study/results_folder.hpp"

namespace pav::study {
namespace fs = std::filesystem;
using recordings::ConfigError;
using Clock = std::chrono::steady_clock;

namespace {

std::string hostName() {
  char b[256] = {};
  gethostname(b, sizeof b - 1);
  return b;
}

// The row as the cell starts (status running): when, where, which process.
void startRow(CellRow& row, StudyIndex& index) {
  row.started_utc = wallUtc();
  row.host = hostName();
  row.pid = getpid();
  index.started(row);
}

void endRow(CellRow& row, Clock::time_point t0, const char* status) {
  row.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  row.finished_utc = wallUtc();
  row.status = status;
}

// An experiment cell's row, as the cell describes it (what started() records).
CellRow cellRow(const Cell& c) {
  CellRow row;
  row.cell = static_cast<std::int64_t>(c.index);
  row.config_hash = c.config_hash;
  row.participant = c.participant_id;
  row.condition = c.condition_name;
  row.position = static_cast<std::int64_t>(c.position);
  row.scenario = c.scenario_name;
  row.lesson = c.lesson;
  row.seed = c.seed;
  row.session = c.session;
  return row;
}

// The index's metrics of a flown cell: every column analyze gives (the metrics, the airspace metrics, the
// haptic cue statistics: docs/metrics.md), recomputed from the session as written; a cell that failed has
// only the summary's metrics.
std::vector<MetricRow> indexMetrics(const std::string& dir, const std::string& session,
                                    const recordings::Summary& summary, int rc) {
  std::vector<MetricRow> metrics;
  std::error_code ec;
  const fs::path path = fs::path(dir) / session;
  if (rc == 0 && fs::is_regular_file(path, ec)) {
    const auto r = analyzeSessionFile(path.string());
    for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k)
      metrics.push_back({recordings::analysisColumnName(k), recordings::analysisColumnUnit(k),
                         recordings::analysisColumnValue(k, r.a)});
    return metrics;
  }
  for (const auto& def : recordings::metricDefs())
    metrics.push_back({def.name, def.unit, def.get(summary.metrics)});
  return metrics;
}

// The index's metrics of a cell's session (indexMetrics); a lesson cell's verdict and points also in the row
// and as two more metrics (docs/studies.md#lessons).
std::vector<MetricRow> cellMetrics(const std::string& dir, const Cell& c, const recordings::Summary& summary,
                                   int rc, CellRow& row) {
  auto metrics = indexMetrics(dir, c.session, summary, rc);
  if (!c.lesson.empty() && summary.lesson) {
    const auto& r = *summary.lesson;
    row.lesson_passed = r.passed;
    row.lesson_score = r.score;
    row.lesson_max_score = r.max_score;
    metrics.push_back({"lesson_passed", "1", r.passed ? 1.0 : 0.0});
    metrics.push_back({"lesson_score", "points", r.score});
  }
  return metrics;
}

// A requeued task while the first still runs, or two schedulers on one folder: the other process flies it.
bool flownByAnother(const BatchStudy& b, const fs::path& journal, std::size_t i) {
  if (!recordings::journalInUse(journal.string())) return false;
  std::printf("cell %zu of %zu: skipped, another process is flying it now (%s is in use)\n", i, b.cells,
              journal.string().c_str());
  return true;
}

// The journals a flight of the cell writes, in either format of its session (a study resumed with or
// without --plain).
std::vector<fs::path> cellJournals(const std::string& dir, std::size_t i) {
  std::vector<fs::path> journals;
  for (const auto format : {CellFormat::kZstd, CellFormat::kPlain})
    journals.push_back(fs::path(dir) / (cellPath(StudyKind::kExperiment, i, format) + ".journal"));
  return journals;
}

// Whether the cell need not fly: its session exists for this configuration, in either format (then its row
// is re-indexed when the index lacks it), or another process flies it now. A damaged session is set aside
// and a journal an interrupted run left is removed: the cell is deterministic, so it flies again, in the
// format asked for.
bool skipCell(const BatchStudy& b, const std::string& dir, const Cell& c) {
  const std::size_t i = c.index;
  std::string damage;
  const std::string rel = existingCellPath(dir, StudyKind::kExperiment, i, b.experiment->format);
  const auto existing = existingResult(dir, rel, c.config_hash, StudyKind::kExperiment, &damage);
  if (existing == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists for this configuration (%s)\n", i, b.cells, rel.c_str(),
                c.config_hash.c_str());
    if (reindexSessions(b, dir, {i}, *openIndex(b, dir)) > 0)
      std::printf("cell %zu of %zu: its row re-indexed from the session (the index did not list it)\n", i,
                  b.cells);
    return true;
  }
  if (existing == Existing::kDamaged) setDamagedAside(dir, rel, damage);
  for (const auto& journal : cellJournals(dir, i))
    if (flownByAnother(b, journal, i)) return true;
  std::error_code ec;
  for (const auto& journal : cellJournals(dir, i)) {
    if (!fs::exists(journal, ec)) continue;
    std::fprintf(stderr, "pavtrainer: %s: an interrupted run's journal; the cell is flown again\n",
                 journal.string().c_str());
    fs::remove(journal, ec);
  }
  return false;
}

// fly with the results folder as the working directory (the cell's paths are relative to it: the same bytes
// anywhere); the working directory restored whatever happens.
int flyInFolder(const std::string& dir, const std::vector<std::string>& args, const FlyCell& fly,
                recordings::Summary* summary) {
  const fs::path here = fs::current_path();
  try {
    fs::current_path(dir);
    const int rc = fly(args, summary);
    fs::current_path(here);
    return rc;
  } catch (...) {
    std::error_code ec;
    fs::current_path(here, ec);
    throw;
  }
}

// A flight that threw, started at the same moment as another process flying this cell: that process made
// the journal first (the cell is its own, its row its own to finish), or finished the cell meanwhile.
bool takenMeanwhile(const BatchStudy& b, const std::string& dir, const Cell& c) {
  for (const auto& journal : cellJournals(dir, c.index))
    if (flownByAnother(b, journal, c.index)) return true;
  std::string why;
  const std::string rel = existingCellPath(dir, StudyKind::kExperiment, c.index, b.experiment->format);
  if (existingResult(dir, rel, c.config_hash, StudyKind::kExperiment, &why) != Existing::kSame) return false;
  std::printf("cell %zu of %zu: skipped, another process flew it meanwhile (%s)\n", c.index, b.cells,
              rel.c_str());
  return true;
}

void printFlown(const BatchStudy& b, const std::string& dir, const Cell& c, const CellRow& row,
                const recordings::Summary& summary) {
  std::string lesson_text;
  if (!c.lesson.empty() && summary.lesson) {
    const auto& r = *summary.lesson;
    char text[256];
    std::snprintf(text, sizeof text, " (lesson %s, %s, %.1f of %.0f points)", c.lesson.c_str(),
                  r.passed ? "passed" : "failed", r.score, r.max_score);
    lesson_text = text;
  }
  std::printf("cell %zu of %zu: %s, %s, %s, seed %llu: %s%s in %.2f s -> %s\n", c.index, b.cells,
              c.participant_id.c_str(), c.condition_name.c_str(),
              (c.lesson.empty() ? c.scenario_name : c.lesson).c_str(),
              static_cast<unsigned long long>(c.seed), row.status.c_str(), lesson_text.c_str(), row.wall_s,
              (fs::path(dir) / c.session).string().c_str());
}

}  // namespace

CellPlan planCell(const BatchStudy& b, std::size_t i) {
  if (b.experiment) {
    const auto c = b.experiment->cell(i);
    return {i, c.session, c.config_hash};
  }
  return {i, cellPath(StudyKind::kSafety, i), recordings::fnv1a64Hex(b.canonical + ":" + std::to_string(i))};
}

std::string cellCommandLine(const BatchStudy& b, const std::string& dir, std::size_t i) {
  const auto args = flyCommandLine(*b.experiment, b.experiment->cell(i));
  std::string line = "cd " + shellQuote(dir) + " && pavtrainer";
  for (const auto& a : args) {
    if (a.find('\0') != std::string::npos)
      throw ConfigError("(command line)", "--print-command", a.substr(0, a.find('\0')),
                        "an argument holds a NUL byte, which no shell can pass");
    line += " " + shellQuote(a);
  }
  return line;
}

int runExperimentCell(const BatchStudy& b, const std::string& dir, std::size_t i, const FlyCell& fly) {
  const auto c = b.experiment->cell(i);
  fs::create_directories(fs::path(dir) / "sessions");
  fs::create_directories(fs::path(dir) / "pilots");
  if (skipCell(b, dir, c)) return 0;
  auto index = openIndex(b, dir);  // before anything of the cell is written
  std::error_code ec;
  const fs::path pilot = fs::path(dir) / c.pilot_file;
  if (!fs::exists(pilot, ec) || fileBytes(pilot.string()) != c.pilot_script)
    recordings::writeFileAtomically(pilot.string(), c.pilot_script);
  CellRow row = cellRow(c);
  startRow(row, *index);
  const auto t0 = Clock::now();
  recordings::Summary summary;
  int rc = 1;
  try {
    rc = flyInFolder(dir, flyCommandLine(*b.experiment, c), fly, &summary);
  } catch (const std::exception& e) {
    if (takenMeanwhile(b, dir, c)) return 0;
    endRow(row, t0, "failed");
    row.error = e.what();
    index->finished(row, {}, std::nullopt);
    throw;
  }
  endRow(row, t0, rc == 0 ? "done" : "failed");
  row.outcome = summary.status;
  const auto metrics = cellMetrics(dir, c, summary, rc, row);
  index->finished(row, metrics, std::nullopt);
  printFlown(b, dir, c, row, summary);
  return rc;
}

int runSafetyCell(const BatchStudy& b, const std::string& dir, std::size_t i) {
  const auto& s = *b.safety;
  const auto& conds = b.suite.conds;
  const auto plan = planCell(b, i);
  fs::create_directories(fs::path(dir) / "safety");
  std::string damage;
  const auto existing = existingResult(dir, plan.rel, plan.config_hash, StudyKind::kSafety, &damage);
  if (existing == Existing::kSame) {
    std::printf("cell %zu of %zu: skipped, %s exists\n", i, b.cells, plan.rel.c_str());
    return 0;
  }
  if (existing == Existing::kDamaged) setDamagedAside(dir, plan.rel, damage);
  const std::size_t encounter = i / conds.size(), k = i % conds.size();
  auto index = openIndex(b, dir);
  CellRow row;
  row.cell = static_cast<std::int64_t>(i);
  row.config_hash = plan.config_hash;
  row.condition = conds[k].name;
  row.position = static_cast<std::int64_t>(k);
  row.scenario = "encounter " + std::to_string(encounter);
  row.seed = s.seed;
  row.session = plan.rel;
  startRow(row, *index);
  const auto t0 = Clock::now();
  auto results = safety::runRange(s.seed, encounter, 1, b.suite.careless, {conds[k]}, s.overrides, "",
                                  b.suite.participants);
  if (results.size() != 1) throw std::runtime_error("safety cell " + std::to_string(i) + ": no result");
  SafetyRow q;
  q.result = results.front();
  q.result.condition = k;
  q.line = safety::resultLine(q.result);
  recordings::writeFileAtomically((fs::path(dir) / plan.rel).string(),
                                  plan.config_hash + "\n" + q.line + "\n");
  endRow(row, t0, "done");
  row.outcome = q.result.collisions > 0 ? "collided" : "clear";
  q.cell = row.cell;
  q.encounter = static_cast<std::int64_t>(encounter);
  q.family = safety::familyName(static_cast<safety::Family>(q.result.family));
  q.condition = conds[k].name;
  index->finished(row, {}, q);
  std::printf("cell %zu of %zu: encounter %zu (%s), %s: %s in %.2f s\n", i, b.cells, encounter,
              q.family.c_str(), q.condition.c_str(), row.outcome.c_str(), row.wall_s);
  return 0;
}

std::size_t reindexSessions(const BatchStudy& b, const std::string& dir,
                            const std::vector<std::size_t>& cells, StudyIndex& index) {
  if (!b.experiment || cells.empty()) return 0;
  std::set<std::int64_t> listed;
  for (const auto& r : index.cells())
    if (r.status == "done") listed.insert(r.cell);
  std::size_t added = 0;
  for (const auto i : cells) {
    if (listed.count(static_cast<std::int64_t>(i))) continue;
    auto c = b.experiment->cell(i);
    c.session = existingCellPath(dir, StudyKind::kExperiment, i, b.experiment->format);  // either format
    const auto session = recordings::readSession((fs::path(dir) / c.session).string());
    auto row = cellRow(c);
    row.started_utc = row.finished_utc = session.created_utc;
    row.host = "(re-indexed from the session)";
    index.started(row);
    row.status = "done";
    row.outcome = session.summary.status;
    const auto metrics = cellMetrics(dir, c, session.summary, 0, row);
    index.finished(row, metrics, std::nullopt);
    ++added;
  }
  return added;
}

}  // namespace pav::study

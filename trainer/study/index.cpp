#include "trainer/study/index.hpp"

#include <sqlite3.h>

#include <stdexcept>

namespace pav::study {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS cells (
  cell INTEGER PRIMARY KEY, config_hash TEXT NOT NULL, status TEXT NOT NULL,
  participant TEXT, condition TEXT, position INTEGER, scenario TEXT, seed INTEGER, session TEXT, outcome TEXT,
  started_utc TEXT, finished_utc TEXT, wall_s REAL, host TEXT, pid INTEGER, runs INTEGER, error TEXT,
  lesson TEXT, lesson_passed INTEGER, lesson_score REAL, lesson_max_score REAL);
CREATE TABLE IF NOT EXISTS metrics (
  cell INTEGER NOT NULL, metric TEXT NOT NULL, value REAL, unit TEXT, PRIMARY KEY (cell, metric));
CREATE TABLE IF NOT EXISTS safety (
  cell INTEGER PRIMARY KEY, encounter INTEGER, family TEXT, condition TEXT,
  collisions INTEGER, ground_contacts INTEGER, min_clearance_m REAL, standoff_m REAL,
  reversals INTEGER, reversals_any INTEGER, bounces INTEGER, reached INTEGER, reach_s REAL,
  nominal_s REAL, speed_mps REAL, line TEXT);
)sql";

sqlite3* handle(void* p) {
  return static_cast<sqlite3*>(p);
}

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& text(int i, const std::string& v) {
    sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& integer(int i, std::int64_t v) {
    sqlite3_bind_int64(st_, i, v);
    return *this;
  }
  Statement& flag(int i, std::optional<bool> v) {
    if (v)
      sqlite3_bind_int64(st_, i, *v ? 1 : 0);
    else
      sqlite3_bind_null(st_, i);
    return *this;
  }
  Statement& real(int i, std::optional<double> v) {
    // NaN is stored as NULL (SQLite has no NaN): "undefined", as in the CSVs.
    if (v && *v == *v)
      sqlite3_bind_double(st_, i, *v);
    else
      sqlite3_bind_null(st_, i);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(st_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail("step");
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
    return false;
  }
  std::string column(int i) {
    const auto* t = sqlite3_column_text(st_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::int64_t columnInt(int i) { return sqlite3_column_int64(st_, i); }
  double columnReal(int i) { return sqlite3_column_double(st_, i); }
  sqlite3_stmt* raw() { return st_; }
  bool null(int i) { return sqlite3_column_type(st_, i) == SQLITE_NULL; }

 private:
  [[noreturn]] void fail(const char* what) {
    throw std::runtime_error(path_ + ": sqlite " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
  std::string path_;
};

}  // namespace

StudyIndex::StudyIndex(const std::string& path, const std::map<std::string, std::string>& meta, bool verify)
    : path_(path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(path + ": cannot open the study index: " + msg);
  }
  db_ = db;
  sqlite3_busy_timeout(db, 60000);
  if (verify) {
    Statement check(db, "PRAGMA quick_check", path_);
    const std::string verdict = check.step() ? check.column(0) : std::string("no answer");
    while (check.step()) {
    }
    if (verdict != "ok") {
      sqlite3_close(db);
      db_ = nullptr;
      throw std::runtime_error(path + ": the study index is damaged (SQLite's quick_check: " + verdict + ")");
    }
  }
  // Switching to WAL takes an exclusive lock and is not retried by the busy handler: cells starting at the
  // same moment (an array's tasks, --jobs) retry it here for up to a minute.
  for (int attempt = 0;; ++attempt) {
    const int rc = sqlite3_exec(db, "PRAGMA journal_mode=WAL", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) break;
    if ((rc != SQLITE_BUSY && rc != SQLITE_LOCKED) || attempt >= 1200)
      exec("PRAGMA journal_mode=WAL");  // throws
    sqlite3_sleep(50);
  }
  exec("PRAGMA synchronous=NORMAL");
  exec("BEGIN IMMEDIATE");
  try {
    exec(kSchema);
    // A cells table another program made (same name, another layout) is not this index.
    {
      Statement cols(db,
                     "SELECT count(*) FROM pragma_table_info('cells') WHERE name IN ('cell', 'config_hash', "
                     "'status', 'session', 'runs', 'error', 'started_utc', 'finished_utc')",
                     path_);
      const bool ours = cols.step() && cols.columnInt(0) == 8;
      while (cols.step()) {
      }
      if (!ours)
        throw std::runtime_error(path_ + ": is not a study index (its cells table has another layout)");
    }
    // An index made before lesson cells existed gets their columns (nothing else changes).
    {
      Statement info(db, "SELECT count(*) FROM pragma_table_info('cells') WHERE name = 'lesson'", path_);
      const bool has = info.step() && info.columnInt(0) > 0;
      while (info.step()) {
      }
      if (!has)
        exec(
            "ALTER TABLE cells ADD COLUMN lesson TEXT; ALTER TABLE cells ADD COLUMN lesson_passed INTEGER; "
            "ALTER TABLE cells ADD COLUMN lesson_score REAL; ALTER TABLE cells ADD COLUMN lesson_max_score "
            "REAL;");
    }
    Statement st(db, "INSERT OR IGNORE INTO study (key, value) VALUES (?1, ?2)", path_);
    for (const auto& [k, v] : meta) {
      st.text(1, k).text(2, v);
      st.step();
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(db);  // the destructor of an object never made does not run
    db_ = nullptr;
    throw;
  }
}

StudyIndex::~StudyIndex() {
  sqlite3_close(handle(db_));
}

void StudyIndex::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(handle(db_), sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": sqlite: " + msg);
  }
}

void StudyIndex::started(const CellRow& r) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement st(
        handle(db_),
        "INSERT INTO cells (cell, config_hash, status, participant, condition, position, scenario, seed, "
        "session, outcome, started_utc, finished_utc, wall_s, host, pid, runs, error, lesson, lesson_passed, "
        "lesson_score, lesson_max_score) VALUES "
        "(?1, ?2, 'running', ?3, ?4, ?5, ?6, ?7, ?8, NULL, ?9, NULL, NULL, ?10, ?11, 1, NULL, ?12, NULL, "
        "NULL, "
        "NULL) "
        "ON CONFLICT (cell) DO UPDATE SET config_hash = excluded.config_hash, status = 'running', "
        "participant = excluded.participant, condition = excluded.condition, position = excluded.position, "
        "scenario = excluded.scenario, seed = excluded.seed, session = excluded.session, outcome = NULL, "
        "started_utc = excluded.started_utc, finished_utc = NULL, wall_s = NULL, host = excluded.host, "
        "pid = excluded.pid, runs = cells.runs + 1, error = NULL, lesson = excluded.lesson, "
        "lesson_passed = NULL, lesson_score = NULL, lesson_max_score = NULL",
        path_);
    st.integer(1, r.cell).text(2, r.config_hash).text(3, r.participant).text(4, r.condition);
    st.integer(5, r.position)
        .text(6, r.scenario)
        .integer(7, static_cast<std::int64_t>(r.seed))
        .text(8, r.session);
    st.text(9, r.started_utc).text(10, r.host).integer(11, r.pid);
    if (r.lesson.empty())
      sqlite3_bind_null(st.raw(), 12);
    else
      st.text(12, r.lesson);
    st.step();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(handle(db_), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void StudyIndex::finished(const CellRow& r, const std::vector<MetricRow>& metrics,
                          const std::optional<SafetyRow>& safety) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement st(handle(db_),
                 "UPDATE cells SET status = ?2, outcome = ?3, finished_utc = ?4, wall_s = ?5, error = ?6, "
                 "lesson_passed = ?7, lesson_score = ?8, lesson_max_score = ?9 WHERE cell = ?1",
                 path_);
    st.integer(1, r.cell).text(2, r.status).text(3, r.outcome).text(4, r.finished_utc).real(5, r.wall_s);
    st.text(6, r.error).flag(7, r.lesson_passed).real(8, r.lesson_score).real(9, r.lesson_max_score);
    st.step();
    Statement del(handle(db_), "DELETE FROM metrics WHERE cell = ?1", path_);
    del.integer(1, r.cell);
    del.step();
    Statement m(handle(db_), "INSERT INTO metrics (cell, metric, value, unit) VALUES (?1, ?2, ?3, ?4)",
                path_);
    for (const auto& row : metrics) {
      m.integer(1, r.cell).text(2, row.metric).real(3, row.value).text(4, row.unit);
      m.step();
    }
    if (safety) {
      const auto& s = *safety;
      Statement q(
          handle(db_),
          "INSERT OR REPLACE INTO safety (cell, encounter, family, condition, collisions, ground_contacts, "
          "min_clearance_m, standoff_m, reversals, reversals_any, bounces, reached, reach_s, nominal_s, "
          "speed_mps, line) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
          path_);
      q.integer(1, s.cell)
          .integer(2, s.encounter)
          .text(3, s.family)
          .text(4, s.condition)
          .integer(5, s.collisions);
      q.integer(6, s.ground_contacts)
          .real(7, s.min_clearance_m)
          .real(8, s.standoff_m)
          .integer(9, s.reversals);
      q.integer(10, s.reversals_any)
          .integer(11, s.bounces)
          .integer(12, s.reached ? 1 : 0)
          .real(13, s.reach_s);
      q.real(14, s.nominal_s).real(15, s.speed_mps).text(16, s.line);
      q.step();
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(handle(db_), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

namespace {

std::vector<CellRow> selectCells(sqlite3* db, const std::string& path) {
  Statement st(db,
               "SELECT cell, config_hash, status, participant, condition, position, scenario, seed, session, "
               "outcome, started_utc, finished_utc, wall_s, host, pid, error, lesson, lesson_passed, "
               "lesson_score, lesson_max_score FROM cells ORDER BY cell",
               path);
  std::vector<CellRow> out;
  while (st.step()) {
    CellRow r;
    r.cell = st.columnInt(0);
    r.config_hash = st.column(1);
    r.status = st.column(2);
    r.participant = st.column(3);
    r.condition = st.column(4);
    r.position = st.columnInt(5);
    r.scenario = st.column(6);
    r.seed = static_cast<std::uint64_t>(st.columnInt(7));
    r.session = st.column(8);
    r.outcome = st.column(9);
    r.started_utc = st.column(10);
    r.finished_utc = st.column(11);
    r.wall_s = st.columnReal(12);
    r.host = st.column(13);
    r.pid = st.columnInt(14);
    r.error = st.column(15);
    r.lesson = st.column(16);
    if (!st.null(17)) r.lesson_passed = st.columnInt(17) != 0;
    if (!st.null(18)) r.lesson_score = st.columnReal(18);
    if (!st.null(19)) r.lesson_max_score = st.columnReal(19);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

std::vector<CellRow> StudyIndex::cells() {
  return selectCells(handle(db_), path_);
}

std::vector<CellRow> StudyIndex::readCells(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(path + ": cannot open the study index: " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  try {
    auto rows = selectCells(db, path);
    sqlite3_close(db);
    return rows;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

std::vector<std::string> StudyIndex::safetyLines() {
  Statement st(handle(db_), "SELECT line FROM safety ORDER BY cell", path_);
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.column(0));
  return out;
}

}  // namespace pav::study

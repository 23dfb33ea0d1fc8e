#include "trainer/study/index.hpp"

#include <sqlite3.h>

#include <stdexcept>
#include <type_traits>
#include <variant>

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
  // Binds ?1, ?2, ... to the values in order, each as its type asks.
  template <class... T>
  Statement& values(const T&... v) {
    int i = 0;
    (bind(++i, v), ...);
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
  template <class T>
  void bind(int i, const T& v) {
    if constexpr (std::is_same_v<T, std::string>)
      text(i, v);
    else if constexpr (std::is_same_v<T, bool>)
      integer(i, v ? 1 : 0);
    else if constexpr (std::is_same_v<T, std::optional<bool>>)
      flag(i, v);
    else if constexpr (std::is_integral_v<T>)
      integer(i, static_cast<std::int64_t>(v));
    else
      real(i, v);  // double, std::optional<double>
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
    st.values(r.cell, r.config_hash, r.participant, r.condition, r.position, r.scenario, r.seed, r.session,
              r.started_utc, r.host, r.pid);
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
    st.values(r.cell, r.status, r.outcome, r.finished_utc, r.wall_s, r.error, r.lesson_passed, r.lesson_score,
              r.lesson_max_score);
    st.step();
    Statement del(handle(db_), "DELETE FROM metrics WHERE cell = ?1", path_);
    del.integer(1, r.cell);
    del.step();
    Statement m(handle(db_), "INSERT INTO metrics (cell, metric, value, unit) VALUES (?1, ?2, ?3, ?4)",
                path_);
    for (const auto& row : metrics) {
      m.values(r.cell, row.metric, row.value, row.unit);
      m.step();
    }
    if (safety) {
      const auto& s = *safety;
      const auto& x = s.result;
      Statement q(
          handle(db_),
          "INSERT OR REPLACE INTO safety (cell, encounter, family, condition, collisions, ground_contacts, "
          "min_clearance_m, standoff_m, reversals, reversals_any, bounces, reached, reach_s, nominal_s, "
          "speed_mps, line) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
          path_);
      q.values(s.cell, s.encounter, s.family, s.condition, x.collisions, x.ground_contacts, x.min_clearance_m,
               x.standoff_m, x.reversals, x.reversals_any, x.bounces, x.reached, x.reach_s, x.nominal_s,
               x.speed_mps, s.line);
      q.step();
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(handle(db_), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// The cells table's columns as CellRow holds them: what a read selects, in this order.
using CellField =
    std::variant<std::string CellRow::*, std::int64_t CellRow::*, std::uint64_t CellRow::*, double CellRow::*,
                 std::optional<bool> CellRow::*, std::optional<double> CellRow::*>;
struct CellColumn {
  const char* name;
  CellField field;
};
const CellColumn kCellColumns[] = {
    {"cell", &CellRow::cell},
    {"config_hash", &CellRow::config_hash},
    {"status", &CellRow::status},
    {"participant", &CellRow::participant},
    {"condition", &CellRow::condition},
    {"position", &CellRow::position},
    {"scenario", &CellRow::scenario},
    {"seed", &CellRow::seed},
    {"session", &CellRow::session},
    {"outcome", &CellRow::outcome},
    {"started_utc", &CellRow::started_utc},
    {"finished_utc", &CellRow::finished_utc},
    {"wall_s", &CellRow::wall_s},
    {"host", &CellRow::host},
    {"pid", &CellRow::pid},
    {"error", &CellRow::error},
    {"lesson", &CellRow::lesson},
    {"lesson_passed", &CellRow::lesson_passed},
    {"lesson_score", &CellRow::lesson_score},
    {"lesson_max_score", &CellRow::lesson_max_score},
};

// Column i of the statement's row into the row's field (NULL: "", 0, or none).
void readColumn(Statement& st, int i, const CellField& field, CellRow& r) {
  std::visit(
      Overloaded{[&](std::string CellRow::*m) { r.*m = st.column(i); },
                 [&](std::int64_t CellRow::*m) { r.*m = st.columnInt(i); },
                 [&](std::uint64_t CellRow::*m) { r.*m = static_cast<std::uint64_t>(st.columnInt(i)); },
                 [&](double CellRow::*m) { r.*m = st.columnReal(i); },
                 [&](std::optional<bool> CellRow::*m) {
                   if (!st.null(i)) r.*m = st.columnInt(i) != 0;
                 },
                 [&](std::optional<double> CellRow::*m) {
                   if (!st.null(i)) r.*m = st.columnReal(i);
                 }},
      field);
}

std::vector<CellRow> selectCells(sqlite3* db, const std::string& path) {
  std::string sql = "SELECT ";
  for (const auto& c : kCellColumns) sql += std::string(&c == kCellColumns ? "" : ", ") + c.name;
  Statement st(db, (sql + " FROM cells ORDER BY cell").c_str(), path);
  std::vector<CellRow> out;
  while (st.step()) {
    CellRow r;
    int i = 0;
    for (const auto& c : kCellColumns) readColumn(st, i++, c.field, r);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

std::vector<CellRow> StudyIndex::cells() {
  return selectCells(handle(db_), path_);
}

namespace {

// Runs read(db) on the index at path opened read-only (a report or analyze reads it while cells may still be
// writing), closing it whatever happens.
template <class F>
auto readOnly(const std::string& path, F read) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(path + ": cannot open the study index: " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  try {
    auto out = read(db);
    sqlite3_close(db);
    return out;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

}  // namespace

std::vector<CellRow> StudyIndex::readCells(const std::string& path) {
  return readOnly(path, [&](sqlite3* db) { return selectCells(db, path); });
}

std::map<std::int64_t, std::map<std::string, std::optional<double>>> StudyIndex::readMetrics(
    const std::string& path) {
  return readOnly(path, [&](sqlite3* db) {
    std::map<std::int64_t, std::map<std::string, std::optional<double>>> out;
    Statement st(db, "SELECT cell, metric, value FROM metrics", path);
    while (st.step())
      out[st.columnInt(0)][st.column(1)] =
          st.null(2) ? std::nullopt : std::optional<double>(st.columnReal(2));
    return out;
  });
}

std::vector<std::string> StudyIndex::safetyLines() {
  Statement st(handle(db_), "SELECT line FROM safety ORDER BY cell", path_);
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.column(0));
  return out;
}

}  // namespace pav::study

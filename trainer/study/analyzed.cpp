#include "trainer/study/analyzed.hpp"

#include <filesystem>
#include <utility>
#include <vector>

#include "recordings/session/session_io.hpp"

namespace pav::study {
namespace {

// The header alone: the read stops after it (the frames are never parsed).
struct HeaderSeen {};
struct HeaderOnly final : recordings::SessionVisitor {
  void header(const recordings::Session& h) override {
    session = h;
    seen = true;
    throw HeaderSeen{};
  }
  void frame(const recordings::Frame&) override {}
  void event(const recordings::Event&) override {}
  recordings::Session session;
  bool seen = false;
};

}  // namespace

std::optional<AnalyzedFile> analyzedFromIndex(const std::string& path, const CellRow& row,
                                              const std::map<std::string, std::optional<double>>& columns) {
  if (row.status != "done") return std::nullopt;
  std::vector<std::optional<double>> values;
  for (std::size_t k = 0; k < recordings::analysisColumnCount(); ++k) {
    const auto it = columns.find(recordings::analysisColumnName(k));
    if (it == columns.end()) return std::nullopt;
    values.push_back(it->second);
  }
  HeaderOnly h;
  try {
    recordings::readSession(path, h);
  } catch (const HeaderSeen&) {
  }
  if (!h.seen || !h.session.study || h.session.study->config_hash != row.config_hash ||
      !h.session.lesson_json.empty())
    return std::nullopt;
  const auto recorded = recordings::readRecordedOutcome(path);
  if (!recorded) return std::nullopt;
  AnalyzedFile r;
  r.header = std::move(h.session);
  r.a.path = path;
  recordings::setFactors(r.a, r.header);
  r.a.status = recorded->status;
  r.a.columns = std::move(values);
  r.summary.status = recorded->status;
  r.summary.outcome = recorded->outcome;
  return r;
}

IndexedCells IndexedCells::read(const std::string& dir) {
  IndexedCells cells;
  const auto db = (std::filesystem::path(dir) / "study.sqlite").string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db, ec)) return cells;
  try {
    for (auto& r : StudyIndex::readCells(db)) cells.rows[r.session] = r;
    cells.columns = StudyIndex::readMetrics(db);
  } catch (const std::exception&) {
    cells.rows.clear();  // unreadable: every session from its frames
  }
  return cells;
}

std::optional<AnalyzedFile> IndexedCells::analyzed(const std::string& path, const std::string& rel) const {
  const auto row = rows.find(rel);
  if (row == rows.end()) return std::nullopt;
  const auto c = columns.find(row->second.cell);
  if (c == columns.end()) return std::nullopt;
  return analyzedFromIndex(path, row->second, c->second);
}

}  // namespace pav::study

#include "trainer/study/analyzed.hpp"

#include <vector>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/running_summary.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/session/haptics.hpp"

namespace pav::study {
namespace {

// A SAX read (recordings/session/session_io.hpp): the metrics frame by frame (RunningSummary: the formulas of
// computeMetrics, held equal by tests/recordings), the haptic cue samples of a session flown with a law, and
// the frames themselves only where the airspace metrics need them.
class AnalyzePass final : public recordings::SessionVisitor {
 public:
  explicit AnalyzePass(const recordings::MetricsOptions& o) : options_(o) {}
  void header(const recordings::Session& h) override {
    header_ = h;
    running_.emplace(header_.scenario, options_);
    keep_frames_ = !h.scenario.airspace.empty() || !h.scenario.traffic.empty();
    cues_on_ = h.scenario.haptics.law != haptics::Law::kOff;
    if (!h.lesson_json.empty())
      lesson_.emplace(recordings::lessonFromSession(h.lesson_json, h.lesson_path), h.scenario);
  }
  void frame(const recordings::Frame& f) override {
    running_->frame(f);
    if (lesson_) lesson_->frame(f);
    if (keep_frames_) frames_.push_back(f);
    if (cues_on_) {
      if (const auto c = trainer::recordedCue(f)) cues_.push_back({c->axes, c->intensity, c->saturated});
    }
  }
  void event(const recordings::Event& e) override {
    running_->event(e);
    if (lesson_) lesson_->event(e);
    if (keep_frames_) events_.push_back(e);
  }
  void status(const std::string& st) override { status_ = st; }

  AnalyzedFile result(const std::string& path) const {
    AnalyzedFile r;
    r.header = header_;
    r.summary = running_->summary(status_);
    r.a.path = path;
    recordings::setFactors(r.a, header_);
    r.a.status = status_;
    r.a.metrics = r.summary.metrics;
    if (keep_frames_) {
      auto m = recordings::computeAirspaceMetrics(header_.scenario, frames_, events_);
      if (m.has_airspace) r.a.airspace = m;
    }
    if (!cues_.empty()) r.a.cues = haptics::cueStatistics(cues_, 1.0 / header_.scenario.control_hz);
    if (lesson_) r.lesson = lesson_->result(status_);
    return r;
  }

 private:
  recordings::MetricsOptions options_;
  recordings::Session header_;
  std::optional<recordings::RunningSummary> running_;
  std::optional<recordings::LessonEvaluator> lesson_;
  bool keep_frames_ = false, cues_on_ = false;
  std::vector<recordings::Frame> frames_;
  std::vector<recordings::Event> events_;
  std::vector<haptics::CueSample> cues_;
  std::string status_ = "completed";
};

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

AnalyzedFile analyzeSessionFile(const std::string& path, const recordings::MetricsOptions& options) {
  AnalyzePass pass(options);
  recordings::readSession(path, pass);
  return pass.result(path);
}

}  // namespace pav::study

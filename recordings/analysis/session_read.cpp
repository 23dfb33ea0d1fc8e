#include "recordings/analysis/session_read.hpp"

#include <optional>

#include "recordings/analysis/lesson.hpp"
#include "recordings/analysis/metrics.hpp"
#include "recordings/analysis/running_summary.hpp"

namespace pav::recordings {

Session readSession(const std::string& path) {
  Session s = readSessionRecords(path);
  s.summary = summarize(s.scenario, s.frames, s.events, s.summary.status);
  s.summary.lesson = evaluateLesson(s);
  return s;
}

namespace {

class CollectJournal final : public JournalVisitor {
 public:
  explicit CollectJournal(Session& s) : s_(s) {}
  void header(const Session& h) override { s_ = h; }
  void frame(const Frame& f) override { s_.frames.push_back(f); }
  void event(const Event& e) override { s_.events.push_back(e); }

 private:
  Session& s_;
};

// Frames straight into the session file; events (few) kept for the end of it; the summary frame by frame.
class JournalToSession final : public JournalVisitor {
 public:
  JournalToSession(std::string output, Session& s) : output_(std::move(output)), s_(s) {}
  void header(const Session& h) override {
    s_ = h;
    summary_.emplace(s_.scenario);
    if (!s_.lesson_json.empty())
      lesson_.emplace(lessonFromSession(s_.lesson_json, s_.lesson_path), s_.scenario);
    writer_.emplace(output_, s_);
  }
  void frame(const Frame& f) override {
    summary_->frame(f);
    if (lesson_) lesson_->frame(f);
    writer_->frame(f);
  }
  void event(const Event& e) override {
    summary_->event(e);
    if (lesson_) lesson_->event(e);
    s_.events.push_back(e);
  }
  std::size_t finish() {
    s_.summary = summary_->summary("aborted");
    if (lesson_) s_.summary.lesson = lesson_->result("aborted");
    for (const auto& e : s_.events) writer_->event(e);
    writer_->finish(s_.summary);
    return summary_->frames();
  }

 private:
  std::string output_;
  Session& s_;
  std::optional<RunningSummary> summary_;
  std::optional<LessonEvaluator> lesson_;
  std::optional<SessionWriter> writer_;
};

}  // namespace

Recovery recoverJournal(const std::string& path) {
  Recovery rec;
  CollectJournal collect(rec.session);
  const JournalRead r = readJournal(path, collect);
  rec.lines = r.lines;
  rec.torn_last_line = r.torn_last_line;
  rec.torn_detail = r.torn_detail;
  rec.session.summary = summarize(rec.session.scenario, rec.session.frames, rec.session.events, "aborted");
  rec.session.summary.lesson = evaluateLesson(rec.session);
  return rec;
}

RecoveryWritten recoverJournalTo(const std::string& path, const std::string& output) {
  RecoveryWritten rec;
  JournalToSession to(output, rec.session);
  const JournalRead r = readJournal(path, to);
  rec.lines = r.lines;
  rec.torn_last_line = r.torn_last_line;
  rec.torn_detail = r.torn_detail;
  rec.frames = to.finish();
  return rec;
}

}  // namespace pav::recordings

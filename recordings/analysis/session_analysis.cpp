#include "recordings/analysis/session_analysis.hpp"

#include <utility>

#include "recordings/analysis/airspace_metrics.hpp"
#include "recordings/analysis/recorded_cue.hpp"

namespace pav::recordings {

SessionAnalysis::SessionAnalysis(SessionAnalysisOptions options) : options_(std::move(options)) {}

void SessionAnalysis::header(const Session& h) {
  header_ = h;
  const Scenario& sc = header_.scenario;
  if (options_.summary) running_.emplace(sc, options_.metrics);
  keep_frames_ = options_.airspace && (!sc.airspace.empty() || !sc.traffic.empty());
  cues_on_ = options_.cues && sc.haptics.law != haptics::Law::kOff;
  if (options_.lesson && !h.lesson_json.empty()) {
    lesson_spec_ = lessonFromSession(h.lesson_json, h.lesson_path);
    lesson_.emplace(*lesson_spec_, sc);
  }
}

void SessionAnalysis::frame(const Frame& f) {
  if (running_) running_->frame(f);
  if (lesson_) lesson_->frame(f);
  if (keep_frames_) frames_.push_back(f);
  if (cues_on_) {
    if (const auto c = recordedCue(f)) cues_.push_back({c->axes, c->intensity, c->saturated});
  }
}

void SessionAnalysis::event(const Event& e) {
  if (running_) running_->event(e);
  if (lesson_) lesson_->event(e);
  if (keep_frames_) events_.push_back(e);
}

AnalyzedFile SessionAnalysis::result(const std::string& path) const {
  AnalyzedFile r;
  r.header = header_;
  if (running_) r.summary = running_->summary(status_);
  r.summary.status = status_;
  r.a.path = path;
  setFactors(r.a, header_);
  r.a.status = status_;
  r.a.metrics = r.summary.metrics;
  r.a.tlx = tlx_;
  r.header.tlx = tlx_;
  r.a.sagat = sagat_;
  r.header.sagat = sagat_;
  if (keep_frames_) {
    auto m = computeAirspaceMetrics(header_.scenario, frames_, events_);
    if (m.has_airspace) r.a.airspace = m;
  }
  if (!cues_.empty()) r.a.cues = haptics::cueStatistics(cues_, 1.0 / header_.scenario.control_hz);
  r.lesson_spec = lesson_spec_;
  if (lesson_) r.lesson = lesson_->result(status_);
  return r;
}

AnalyzedFile analyzeSessionFile(const std::string& path, const SessionAnalysisOptions& options) {
  SessionAnalysis pass(options);
  readSession(path, pass);
  return pass.result(path);
}

}  // namespace pav::recordings

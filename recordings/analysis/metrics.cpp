#include "recordings/analysis/metrics.hpp"

#include "recordings/analysis/running_summary.hpp"

namespace pav::recordings {

Metrics computeMetrics(const Scenario& sc, std::span<const Frame> frames, std::span<const Event> events,
                       const MetricsOptions& o) {
  return summarize(sc, frames, events, "completed", o).metrics;
}

Summary summarize(const Scenario& sc, std::span<const Frame> frames, std::span<const Event> events,
                  const std::string& status, const MetricsOptions& o) {
  RunningSummary running(sc, o);
  for (const auto& e : events) running.event(e);
  for (const auto& f : frames) running.frame(f);
  return running.summary(status);
}

}  // namespace pav::recordings

// The lesson flown as a session component: it follows every frame and event (the airspace monitor's gate and
// separation events among them) through recordings::LessonEvaluator, so the HUD can show the task, the timer,
// the gates and the verdict live (live()), and runRecorded writes its result into the summary. It writes no
// frame field and no event: a lesson session replays bit for bit like any other.
#pragma once

#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include "recordings/analysis/lesson.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

class LessonCheck final : public SessionComponent {
 public:
  /// The scenario as flown (after the lesson's forced assist and duration).
  LessonCheck(const recordings::LessonSpec& spec, const recordings::Scenario& scenario)
      : spec_(spec), evaluator_(spec, scenario) {}
  void onFrame(const recordings::Frame& f) override { evaluator_.frame(f); }
  void onEvent(const recordings::Event& e) override { evaluator_.event(e); }
  /// Task text, elapsed time, time limit, gates passed / total, the current verdict.
  recordings::LessonLive live() const { return evaluator_.live(); }
  recordings::LessonResult result(const std::string& status) const { return evaluator_.result(status); }
  const recordings::LessonSpec& spec() const { return spec_; }

 private:
  recordings::LessonSpec spec_;
  recordings::LessonEvaluator evaluator_;
};

/// The lesson's scenario as it is flown: the lesson's duration, and its assist when forced on or off.
/// Throws ConfigError naming the lesson file when a criterion needs what the scenario lacks (a corridor
/// without airways).
void applyLesson(const recordings::LessonSpec& spec, recordings::Scenario& scenario);

/// A progress bar on a terminal for a long headless run: simulated time, the share done, the real-time
/// factor and the time left, redrawn in place at most every 0.2 s of wall time, then a last line at the end.
/// On anything that is not a terminal (a pipe, a file, CI's log) it writes nothing. The wall clock decides
/// only when to draw, never what the simulation computes.
class ProgressBar final : public SessionComponent {
 public:
  /// fd: where to draw (stderr); duration_s: the session's planned length. wall_s: a monotonic clock in
  /// seconds (tests pass their own).
  ProgressBar(int fd, double duration_s, std::function<double()> wall_s = {});
  void onFrame(const recordings::Frame& f) override;
  void onSessionEnd(bool aborted) override;
  bool active() const { return active_; }

 private:
  void draw(double t_s, bool final);
  int fd_;
  double duration_s_;
  std::function<double()> wall_s_;
  bool active_ = false;
  double start_wall_ = 0.0, last_draw_ = -1.0, t_s_ = 0.0;
};

/// One line of the bar (no carriage return): "  12.3 / 60.0 s [#####...............]  20%  x45.1  ETA 0:03".
std::string progressLine(double t_s, double duration_s, double wall_elapsed_s);

}  // namespace pav::trainer

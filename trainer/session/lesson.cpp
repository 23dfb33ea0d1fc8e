#include "trainer/session/lesson.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "recordings/scenario/config_error.hpp"

namespace pav::trainer {

void applyLesson(const recordings::LessonSpec& spec, recordings::Scenario& sc) {
  if (spec.duration_s) sc.duration_s = *spec.duration_s;
  if (spec.assist == recordings::LessonAssist::kOn) sc.assist = true;
  if (spec.assist == recordings::LessonAssist::kOff) sc.assist = false;
  if (spec.corridor_max_deviation_m && sc.airspace.airways.empty()) {
    throw recordings::ConfigError(spec.file, "criteria.corridor", "{...}",
                                  "the scenario " + spec.scenario + " has no airway to keep to");
  }
  if (sc.duration_s + 1e-9 < spec.time_limit_s) {
    throw recordings::ConfigError(
        spec.file, "time_limit", std::to_string(spec.time_limit_s),
        "is longer than the flight (" + std::to_string(sc.duration_s) + " s): give a duration");
  }
}

std::string progressLine(double t_s, double duration_s, double wall_s) {
  constexpr int kWidth = 20;
  const double share = duration_s > 0 ? std::clamp(t_s / duration_s, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(share * kWidth));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  char rtf[32] = "   -";
  char eta[32] = "-:--";
  if (wall_s > 0 && t_s > 0) {
    const double factor = t_s / wall_s;
    std::snprintf(rtf, sizeof rtf, "%6.1f", factor);
    const long left = std::lround(std::max(0.0, duration_s - t_s) / factor);
    std::snprintf(eta, sizeof eta, "%ld:%02ld", left / 60, left % 60);
  }
  char line[160];
  std::snprintf(line, sizeof line, "%7.1f / %.1f s [%s] %3d%%  x%s real time  ETA %s", t_s, duration_s,
                bar.c_str(), static_cast<int>(std::floor(share * 100.0)), rtf, eta);
  return line;
}

ProgressBar::ProgressBar(int fd, double duration_s, std::function<double()> wall_s)
    : fd_(fd), duration_s_(duration_s), wall_s_(std::move(wall_s)), active_(isatty(fd) == 1) {
  if (!wall_s_) {
    wall_s_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  }
  if (active_) start_wall_ = wall_s_();
}

void ProgressBar::draw(double t_s, bool final) {
  std::string text(1, '\r');  // appended, not concatenated: GCC 12's false -Wrestrict (bug 105329)
  text.append(progressLine(t_s, duration_s_, wall_s_() - start_wall_));
  if (final) text.push_back('\n');
  // A terminal that will not take it loses a frame of the bar, nothing else.
  [[maybe_unused]] const auto n = write(fd_, text.data(), text.size());
}

void ProgressBar::onFrame(const recordings::Frame& f) {
  t_s_ = f.t_s;
  if (!active_) return;
  const double now = wall_s_();
  if (last_draw_ >= 0 && now - last_draw_ < 0.2) return;
  last_draw_ = now;
  draw(f.t_s, false);
}

void ProgressBar::onSessionEnd(bool) {
  if (!active_) return;
  draw(t_s_, true);
  active_ = false;
}

}  // namespace pav::trainer

// The debrief video (fly --video, replay --video): the live view's picture and HUD rendered headless
// (OSMesa) at a fixed rate of simulated time, piped as raw RGB to Debian's ffmpeg, written as H.264 (yuv420p,
// +faststart) MP4. Frame k shows the session at t = k / fps (the first control tick at or after it). The file
// appears only when complete (written beside it, then renamed). No SDL, GL or ffmpeg headers here.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "recordings/scenario/scenario.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

struct VideoOptions {
  std::string path;  // .mp4
  double fps = 30.0;
  int width = 1280, height = 720;
  ViewMode mode = ViewMode::kChase;
  bool progress = false;          // a progress bar on stderr (the caller checks it is a terminal)
  std::function<HudTask()> task;  // a lesson's task line and clock, read every control tick; may be empty
};

/// "WxH" -> (W, H), both even and in [64, 4096]; throws recordings::ConfigError naming option.
std::pair<int, int> parseVideoSize(const std::string& text, const std::string& option = "--video-size");
/// Checks the options before anything flies: fps in (0, 240], an even size, a path ending in .mp4, ffmpeg on
/// the PATH. Throws recordings::ConfigError naming the option.
void checkVideoOptions(const VideoOptions& options);
/// With the flight's duration known: at least one frame (round(duration x fps) >= 1), and no FILE.partial
/// beside the video (another video being written there, or one a crash left: never overwritten). Throws
/// recordings::ConfigError (exit 2) before anything flies.
void checkVideoFlight(const VideoOptions& options, double duration_s);

class VideoRecorder final : public SessionComponent {
 public:
  /// Starts ffmpeg. The scenario and world must outlive the recorder; the video covers the scenario's
  /// duration (round(duration * fps) frames) or less if the session ends early.
  VideoRecorder(const recordings::Scenario& scenario, const World& world, const VideoOptions& options);
  ~VideoRecorder() override;  // an unfinished video is discarded

  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;
  void onEvent(const recordings::Event& e) override;
  /// Closes the pipe, waits for ffmpeg and renames the file into place; throws std::runtime_error naming the
  /// file if ffmpeg failed. Call once after the session. With results, the video ends on the results screen
  /// for kResultsSeconds more (over its last frame).
  void finish(const ResultsScreen* results = nullptr);
  static constexpr double kResultsSeconds = 4.0;
  std::int64_t frames() const;
  double renderSeconds() const;  // wall time spent rendering and piping

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pav::trainer

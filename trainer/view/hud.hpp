// What the live view and the debrief video show over the scene, gathered from the session as it flies
// (HudTracker), and how they draw it (ViewRenderer, view_renderer.hpp). No SDL, GL or ffmpeg here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "recordings/session.hpp"
#include "trainer/session/runner.hpp"

namespace pav::trainer {

/// The three views a key or pad button cycles through.
enum class ViewMode { kChase, kFirstPerson, kTopDown };
ViewMode nextView(ViewMode mode);
const char* viewName(ViewMode mode);

/// A lesson's slot on the HUD: the task line and its timer, both optional (a plain struct the lessons fill).
struct HudTask {
  std::optional<std::string> text;  // "Fly through the gates in order"
  std::optional<double> time_s;     // the lesson's clock (counting up or down), shown as m:ss
};

/// Everything one HUD frame shows.
struct HudState {
  recordings::Frame frame;  // the newest frame
  std::vector<Eigen::Vector3d>
      soi_B;  // the sensed points inside the SOI (body frame), at most a few thousand
  bool assist_on = true;
  bool haptics_available = false, haptics_on = true;
  bool paused = false;
  bool draw_vehicle = true;         // the vehicle's model (first person: never; a test draws without it)
  std::int64_t next_gate = 1;       // order of the next gate to fly (gates passed + 1)
  double collision_until_s = -1.0;  // show the warning until then (simulated time)
  bool in_geofence = false, in_los = false, sensor_stale = false, pad_unplugged = false;
  ViewMode mode = ViewMode::kChase;
  HudTask task;
  std::string notice;  // a short line ("assist off", "view: top-down"), shown until notice_until_s
  double notice_until_s = -1.0;
};

/// Keeps a HudState up to date from the session's ticks and events (the live view and the video own one).
class HudTracker {
 public:
  explicit HudTracker(const recordings::Scenario& scenario);
  /// Stage 7: the frame and the tick's reading (its SOI points are copied).
  void control(const TickData& d, const recordings::Frame& f);
  void event(const recordings::Event& e);
  HudState& state() { return state_; }
  const HudState& state() const { return state_; }

 private:
  double r_soi_m_;
  HudState state_;
};

}  // namespace pav::trainer

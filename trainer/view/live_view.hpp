// The live view (fly --view): an SDL window showing the session as it flies, drawn by ViewRenderer, with the
// HUD; its keys and pad buttons pause, reset, toggle the assist and the haptics, cycle the views and quit.
// Its events come through the session's one SDL event pump. No SDL in this header.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "input/sdl_events.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sagat_probes.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/world/world.hpp"

namespace pav::trainer {

struct LiveViewOptions {
  int width = 960, height = 540;
  double max_fps = 60.0;                 // wall-clock cap on redraws (the simulation does not wait for it)
  std::optional<double> screenshot_t_s;  // --screenshot-at T:FILE: the window's frame at simulated time T
  std::string screenshot_path;
  std::function<void(bool)> set_haptics;  // the pilot toggled the haptics (the devices mute); may be empty
  std::function<HudTask()> task;  // a lesson's task line and clock, read every control tick; may be empty
  std::function<std::string()>
      flight_mode;  // the pilot's assisted flight mode, read every tick; may be empty
  // The results screen: how long it waits for a key (none: until the trainee leaves), and a PNG of it.
  std::optional<double> results_wait_s;
  std::string results_screenshot_path;
};

/// What the trainee chose on the results screen.
enum class ResultsChoice { kQuit, kRetry, kReplay };

/// True when a display is there to open a window on (DISPLAY or WAYLAND_DISPLAY, or SDL_VIDEODRIVER set).
bool displayAvailable();

/// "--screenshot-at T:FILE" -> (T, FILE); throws recordings::ConfigError naming the option and value.
std::pair<double, std::string> parseScreenshotAt(const std::string& text);

class LiveView final : public SessionComponent {
 public:
  /// Opens the window (throws recordings::ConfigError when there is no display, std::runtime_error when SDL
  /// cannot open one). The scenario, world and pump must outlive the view.
  LiveView(const recordings::Scenario& scenario, const World& world, input::SdlEventPump& pump,
           const LiveViewOptions& options);
  ~LiveView() override;

  void beforeControl(const TickContext& ctx) override;  // pause: waits here, drawing, until resumed
  void requestControls(const TickContext& ctx, TickRequests& rq) override;
  void afterControl(const TickContext& ctx, const TickData& d, recordings::Frame& f,
                    EventSink& events) override;
  void onEvent(const recordings::Event& e) override;
  StopRequest stopRequest() override;
  void onSessionEnd(bool aborted) override;

  /// After the session: the results screen over the last frame, until a key: R retry, P watch the replay,
  /// Q / Esc / the close box quit (or the options' wait runs out: quit).
  ResultsChoice showResults(const ResultsScreen& results);
  /// After the session, before the results: the NASA-TLX over the last frame (the six subscales, and the 15
  /// pairs when weighted), answered by keys or pad (trainer/view/questionnaire.hpp); none when the trainee
  /// skips it (Esc), closes the window, or the options' results wait runs out.
  std::optional<recordings::Tlx> askTlx(bool weighted);
  /// During the flight (a SagatProbes' beforeControl: no simulated time passes while it waits), the SAGAT
  /// probe's page over a blank screen, the scene hidden (trainer/view/sagat_page.hpp): one answer per query.
  /// None when the window is closed; when the options' results wait runs out, what was confirmed by then
  /// (the rest "don't know"). The freeze counts as one of pauses().
  std::optional<std::vector<recordings::SagatAnswer>> askSagat(const SagatAsk& ask);
  /// Plays a recorded session's frames in the window in real time with its HUD (no re-simulation), drawn
  /// over `world` (the session's scenario built again: the flight's own is gone after the session; it must
  /// outlive the view): Space pauses, Left/Right seek 5 s, [ and ] halve and double the speed, Esc / Q / the
  /// end go back.
  void playBack(const recordings::Session& session, const World& world);

  /// The lesson's slot on the HUD.
  void setTask(const HudTask& task);
  /// The last frame drawn (width * height * 3, top row first), what a screenshot writes.
  const std::vector<std::uint8_t>& lastFrame() const;
  int width() const;
  int height() const;
  std::int64_t framesDrawn() const;
  /// How many times the flight was paused (and resumed): each restarts the real-time clock.
  std::int64_t pauses() const;
  std::uint32_t windowId() const;  // SDL's id of the window (what its window events carry)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The window's person answers the SAGAT probes (LiveView::askSagat); the view must outlive it.
class WindowSagatAnswerer final : public SagatAnswerer {
 public:
  explicit WindowSagatAnswerer(LiveView& view) : view_(view) {}
  std::optional<std::vector<recordings::SagatAnswer>> answer(const SagatAsk& ask) override;
  std::string source() const override { return "window"; }

 private:
  LiveView& view_;
};

}  // namespace pav::trainer

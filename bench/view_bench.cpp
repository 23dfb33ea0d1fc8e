// view_bench: the live view's frame time on downtown-airways at 1280x720 and 1920x1080, with its HUD and on
// the results screen, against the same scene without the HUD (the baseline, in the same run: ratios), and the
// stereo camera's OSMesa render; and the debrief
// video's rendering speed, in output frames per wall second and against real time. Run under xvfb-run (the
// window frame blits to a real SDL window on the display): scripts/bench.sh does.
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/render/gl/scene.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/pilots.hpp"
#include "trainer/session/plant.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/session/sensor.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/view/video.hpp"
#include "trainer/view/view_renderer.hpp"
#include "trainer/world/world.hpp"

using namespace pav;
using namespace pav::trainer;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Collects the HUD state of every control frame of a flight (the airway autopilot on downtown-airways).
class Collect final : public SessionComponent {
 public:
  explicit Collect(const recordings::Scenario& sc) : tracker_(sc) {}
  void afterControl(const TickContext&, const TickData& d, recordings::Frame& f, EventSink&) override {
    tracker_.control(d, f);
    if (f.tick % 50 == 0) states.push_back(tracker_.state());  // 20 Hz of simulated time
  }
  void onEvent(const recordings::Event& e) override { tracker_.event(e); }
  std::vector<HudState> states;

 private:
  HudTracker tracker_;
};

}  // namespace

int main(int argc, char** argv) {
  const double flight_s = argc > 1 ? std::stod(argv[1]) : 30.0;
  auto sc = recordings::loadScenario(std::string(PAV_SOURCE_DIR) + "/assets/scenarios/downtown-airways.json");
  sc.duration_s = flight_s;
  const World world = buildWorld(sc);
  input::SdlEventPump pump;
  PilotChoice choice;
  choice.kind = PilotChoice::Kind::kScript;
  choice.file = "airway-autopilot";
  auto pilot = makePilot(choice, sc, {}, pump);
  auto sensor = makeSensor(sc, world);
  OdePlant plant(sc, world);
  Collect collect(sc);
  std::vector<SessionComponent*> comps{&collect};
  SessionParts parts{sc, world, *sensor, plant, pilot.get(), comps};
  parts.keep_frames = false;
  runSession(parts);
  std::printf("downtown-airways, airway autopilot, %.0f s: %zu view frames\n", flight_s,
              collect.states.size());

  // The window: the live view's own present path (an RGB frame converted into the window's surface), at the
  // sizes a trainee's window has: the HUD over the scene, the results screen the flight ends on, and the
  // scene alone (the baseline), each over the same states, median and max.
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");  // as the live view: the X11 framebuffer, no libGL
  SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::fprintf(stderr, "view_bench: no display (%s): run under xvfb-run\n", SDL_GetError());
    return 2;
  }
  ResultsScreen results;
  results.title = "Lesson obstacle-with-assist";
  results.verdict = "PASSED 139.5/140";
  results.lines = {{"gates in order: 1/1  40/40 points", ResultsScreen::Tone::kGood},
                   {"clearance >= 0.5 m: 0.62 m  50/50 points", ResultsScreen::Tone::kGood},
                   {"assist on: yes  49.5/50 points", ResultsScreen::Tone::kGood},
                   {"debrief", ResultsScreen::Tone::kHeading},
                   {"distance 61.2 m, max speed 4.1 m/s, assist active 22 % of the time", {}}};
  results.keys = "R retry   P watch the replay   Q quit";
  for (const auto& [W, H] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
    SDL_Window* window = SDL_CreateWindow("view_bench", 0, 0, W, H, SDL_WINDOW_SHOWN);
    ViewRenderer view(sc, world, W, H);
    std::vector<std::uint8_t> rgb, last, shown;
    const auto present = [&](const std::vector<std::uint8_t>& img) {
      SDL_Surface* ws = SDL_GetWindowSurface(window);
      SDL_ConvertPixels(W, H, SDL_PIXELFORMAT_RGB24, img.data(), W * 3, ws->format->format, ws->pixels,
                        ws->pitch);
      SDL_UpdateWindowSurface(window);
      SDL_PumpEvents();
    };
    const auto frameTimes = [&](bool hud, bool results_screen) {
      view.setHud(hud);
      std::vector<double> ms;
      for (const auto& st : collect.states) {
        const auto t0 = Clock::now();
        if (results_screen) {
          view.renderResults(last, results, shown);
          present(shown);
        } else {
          view.render(st, rgb);
          present(rgb);
        }
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      return ms;
    };
    frameTimes(true, false);  // warm-up: textures, glyph cache
    last = rgb;
    const auto with_hud = frameTimes(true, false), scene = frameTimes(false, false);
    const auto on_results = frameTimes(true, true);
    SDL_DestroyWindow(window);
    const double a = median(with_hud), b = median(scene), r = median(on_results);
    const auto max = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
    std::printf(
        "live view %dx%d: with HUD median %.2f ms (max %.2f), results screen %.2f ms (max %.2f), scene alone "
        "%.2f ms (max %.2f)\n",
        W, H, a, max(with_hud), r, max(on_results), b, max(scene));
    std::printf("ratio     %dx%d: with HUD / scene alone %.2f, results screen / scene alone %.2f\n", W, H,
                a / b, r / b);
  }
  // The stereo camera's render (one eye, grey, depth and labels), the sensor's own OSMesa path: the HUD's
  // scene against what a sensor update costs.
  Renderer camera(sc.sensor.rig.camera, renderOptions(sc));
  EyeImage eye;
  std::vector<double> cam_ms;
  for (const auto& st : collect.states) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = st.frame.p_WB;
    const Eigen::Isometry3d X_WC = X_WB * sc.sensor.rig.X_BL();
    const auto t0 = Clock::now();
    const RenderScene scene = sceneAt(sc, world, st.frame.t_s, st.frame.p_WB, viewRadius(sc.sensor));
    camera.render(scene, X_WC, eye);
    cam_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  SDL_Quit();
  std::printf("stereo camera render (752x480 eye) median %.2f ms\n", median(cam_ms));

  // The video: a whole flight through VideoRecorder (render + ffmpeg's H.264), wall clock.
  const std::string out = (std::filesystem::temp_directory_path() / "view_bench.mp4").string();
  std::filesystem::remove(out);
  VideoOptions vo;
  vo.path = out;
  vo.fps = 30;
  vo.width = 1280;
  vo.height = 720;
  auto sc2 = sc;
  const World world2 = buildWorld(sc2);
  auto pilot2 = makePilot(choice, sc2, {}, pump);
  auto sensor2 = makeSensor(sc2, world2);
  OdePlant plant2(sc2, world2);
  const auto t0 = Clock::now();
  VideoRecorder rec(sc2, world2, vo);
  std::vector<SessionComponent*> comps2{&rec};
  SessionParts parts2{sc2, world2, *sensor2, plant2, pilot2.get(), comps2};
  parts2.keep_frames = false;
  runSession(parts2);
  rec.finish();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf(
      "video     %lld frames 1280x720 at 30 fps (%.0f s of flight) in %.1f s wall: %.1f output frames/s, "
      "%.2fx real time (render %.1f s of it)\n",
      static_cast<long long>(rec.frames()), flight_s, wall, static_cast<double>(rec.frames()) / wall,
      flight_s / wall, rec.renderSeconds());
  std::filesystem::remove(out);
  return 0;
}

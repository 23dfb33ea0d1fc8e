// view_bench (issue 13): the live view's frame time with its HUD on downtown-airways, against the same scene
// without the HUD and against the stereo camera's OSMesa render (baselines in the same run); and the debrief
// video's rendering speed, in output frames per wall second and against real time. Run under xvfb-run (the
// window frame blits to a real SDL window on the display): scripts/bench.sh does.
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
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

  // The window: the live view's own present path (an RGB frame converted into the window's surface).
  const int W = 960, H = 540;
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");  // as the live view: the X11 framebuffer, no libGL
  SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::fprintf(stderr, "view_bench: no display (%s): run under xvfb-run\n", SDL_GetError());
    return 2;
  }
  SDL_Window* window = SDL_CreateWindow("view_bench", 0, 0, W, H, SDL_WINDOW_SHOWN);
  ViewRenderer view(sc, world, W, H);
  std::vector<std::uint8_t> rgb;
  const auto present = [&] {
    SDL_Surface* ws = SDL_GetWindowSurface(window);
    SDL_ConvertPixels(W, H, SDL_PIXELFORMAT_RGB24, rgb.data(), W * 3, ws->format->format, ws->pixels,
                      ws->pitch);
    SDL_UpdateWindowSurface(window);
    SDL_PumpEvents();
  };
  const auto frameTimes = [&](bool hud) {
    view.setHud(hud);
    std::vector<double> ms;
    for (const auto& st : collect.states) {
      const auto t0 = Clock::now();
      view.render(st, rgb);
      present();
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    return ms;
  };
  frameTimes(true);  // warm-up: textures, glyph cache
  const auto with_hud = frameTimes(true), without_hud = frameTimes(false);
  // The stereo camera's render (one eye, grey, depth and labels), the sensor's own OSMesa path.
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
  SDL_DestroyWindow(window);
  SDL_Quit();
  const double a = median(with_hud), b = median(without_hud), c = median(cam_ms);
  std::printf(
      "live view %dx%d, median frame time: with HUD %.2f ms (target <= 16 ms: %s), scene alone %.2f ms, "
      "stereo camera render %.2f ms\n",
      W, H, a, a <= 16.0 ? "met" : "MISSED", b, c);
  std::printf("ratio     with HUD / scene alone %.2f, with HUD / camera render %.2f; max with HUD %.2f ms\n",
              a / b, a / c, *std::max_element(with_hud.begin(), with_hud.end()));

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

// One 752x480 stereo frame stage by stage (render both eyes, match, reproject, voxel) and in total, against
// the plain path (full-image reprojectImageTo3D into a PCL cloud, then VoxelGrid) in the same run; and the
// head-on scenario flown with the stereo sensor at 20 Hz. Wall-clock time throughout: OSMesa and OpenCV work
// on threads of their own, which the CPU time of this thread would not count.
#include <benchmark/benchmark.h>

#include <chrono>

#include "avoidance/perception.hpp"
#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "trainer/render/gl/render.hpp"
#include "trainer/render/gl/scene.hpp"
#include "trainer/session/camera_sensor.hpp"
#include "trainer/session/runner.hpp"
#include "trainer/world/world.hpp"

namespace {

// The paper's street in miniature: the head-on cube, a textured building each side, textured ground.
struct Frame {
  pav::recordings::Scenario sc;
  pav::trainer::World world;
  pav::trainer::RenderScene scene;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Frame() {
    // The stereo sensor of paper-headon-stereo.json, a textured ground (the heavier case).
    sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon-stereo.json");
    sc.scene.ground = pav::recordings::SceneSpec::Ground::kTextured;
    pav::recordings::ObstacleSpec left, right;
    left.id = 2;
    left.center_W = Eigen::Vector3d(14, 9, 6);
    left.size_m = Eigen::Vector3d(20, 6, 12);
    right = left;
    right.id = 3;
    right.center_W.y() = -9;
    sc.obstacles.push_back(left);
    sc.obstacles.push_back(right);
    world = pav::trainer::buildWorld(sc);
    scene = pav::trainer::sceneAt(sc, world, 0.0);
    X_WB.translation() = Eigen::Vector3d(7.0, 0.0, 1.0);  // 4 m short of the cube's face
  }
  const pav::avoidance::StereoRig& rig() const { return sc.sensor.rig; }
};

Frame& frame() {
  static Frame f;
  return f;
}

struct Eyes {
  pav::trainer::Renderer renderer{frame().rig().camera};
  pav::trainer::EyeImage left, right;
  void render() {
    renderer.render(frame().scene, frame().X_WB * frame().rig().X_BL(), left, false, false);
    renderer.render(frame().scene, frame().X_WB * frame().rig().X_BR(), right, false, false);
  }
  pav::avoidance::GrayView l() const { return {left.grey.data(), left.width, left.height}; }
  pav::avoidance::GrayView r() const { return {right.grey.data(), right.width, right.height}; }
};

Eyes& eyes() {
  static Eyes e;
  static bool once = (e.render(), true);
  (void)once;
  return e;
}

pav::avoidance::StereoPipeline& pipeline() {
  static pav::avoidance::StereoPipeline p(frame().rig(), frame().sc.sensor.matcher, frame().sc.sensor.filter);
  return p;
}

void perFrame(benchmark::State& state) {
  state.counters["rate"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void renderEyes(benchmark::State& state) {
  Eyes e;
  for (auto _ : state) e.render();
  perFrame(state);
}

void match(benchmark::State& state) {
  auto& e = eyes();
  for (auto _ : state) pipeline().match(e.l(), e.r());
  perFrame(state);
}

void reproject(benchmark::State& state) {
  auto& e = eyes();
  pipeline().match(e.l(), e.r());
  pav::avoidance::Cloud cloud;
  for (auto _ : state) pipeline().reproject(nullptr, cloud);
  state.counters["points"] = static_cast<double>(cloud.points_B.size());
  perFrame(state);
}

void voxel(benchmark::State& state) {
  auto& e = eyes();
  pipeline().match(e.l(), e.r());
  pav::avoidance::Cloud full, cloud;
  pipeline().reproject(nullptr, full);
  for (auto _ : state) {
    state.PauseTiming();
    cloud = full;
    state.ResumeTiming();
    pav::avoidance::voxelFilter(cloud, frame().sc.sensor.filter.voxel_leaf_m);
  }
  state.counters["points"] = static_cast<double>(cloud.points_B.size());
  perFrame(state);
}

// Read noise (sensor.image_noise) on both eyes: what it adds to a frame when a scenario asks for it.
void imageNoise(benchmark::State& state) {
  auto& e = eyes();
  pav::trainer::ImageNoise noise(2.0, 1, e.left.grey.size());
  auto l = e.left.grey, r = e.right.grey;
  for (auto _ : state) noise.apply(l, r);
  perFrame(state);
}

// The candidate: everything a capture does (render both eyes, match, reproject, voxel), with each stage's
// share of the integrated frame as counters (ms): stages timed alone run with hot caches and idle threads.
void total(benchmark::State& state) {
  Eyes e;
  pav::avoidance::Cloud cloud;
  using Clock = std::chrono::steady_clock;
  double ms[4] = {0, 0, 0, 0};
  const auto lap = [](Clock::time_point& t) {
    const auto now = Clock::now();
    const double d = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return d;
  };
  for (auto _ : state) {
    auto t = Clock::now();
    e.render();
    ms[0] += lap(t);
    pipeline().match(e.l(), e.r());
    ms[1] += lap(t);
    pipeline().reproject(nullptr, cloud);
    ms[2] += lap(t);
    pipeline().voxel(cloud);
    ms[3] += lap(t);
  }
  state.counters["points"] = static_cast<double>(cloud.points_B.size());
  const char* names[4] = {"in_render", "in_match", "in_reproject", "in_voxel"};
  for (int k = 0; k < 4; ++k) state.counters[names[k]] = ms[k] / static_cast<double>(state.iterations());
  perFrame(state);
}

// The baseline: the same render and match, then the plain path.
void plain(benchmark::State& state) {
  Eyes e;
  pav::avoidance::Cloud cloud;
  for (auto _ : state) {
    e.render();
    pipeline().match(e.l(), e.r());
    pipeline().plainPath(cloud);
  }
  state.counters["points"] = static_cast<double>(cloud.points_B.size());
  perFrame(state);
}

// The plain path's reproject + voxel alone, against the fast reproject + voxel.
void plainStages(benchmark::State& state) {
  auto& e = eyes();
  pipeline().match(e.l(), e.r());
  pav::avoidance::Cloud cloud;
  for (auto _ : state) pipeline().plainPath(cloud);
  perFrame(state);
}

void fastStages(benchmark::State& state) {
  auto& e = eyes();
  pipeline().match(e.l(), e.r());
  pav::avoidance::Cloud cloud;
  for (auto _ : state) {
    pipeline().reproject(nullptr, cloud);
    pipeline().voxel(cloud);
  }
  perFrame(state);
}

// Head-on with the stereo sensor at 20 Hz: simulated seconds per wall second.
void headonStereo(benchmark::State& state) {
  auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon-stereo.json");
  sc.duration_s = 10.0;
  for (auto _ : state) {
    auto session = pav::trainer::runSession(sc);
    benchmark::DoNotOptimize(session.summary);
  }
  state.counters["rate"] = benchmark::Counter(sc.duration_s * static_cast<double>(state.iterations()),
                                              benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(renderEyes)
    ->Name("stereo_frame/stage_render_both_eyes")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(match)->Name("stereo_frame/stage_match")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(reproject)->Name("stereo_frame/stage_reproject")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(voxel)->Name("stereo_frame/stage_voxel")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(imageNoise)
    ->Name("stereo_frame/image_noise_both_eyes")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(total)->Name("stereo_frame/total")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(plain)->Name("stereo_frame/plain_total")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(fastStages)->Name("stereo_frame/reproject_voxel")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(plainStages)
    ->Name("stereo_frame/plain_reproject_voxel")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(headonStereo)
    ->Name("sim/headon_stereo_20hz")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

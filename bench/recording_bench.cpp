// Recording cost: one frame to text with the session's writer against an
// nlohmann DOM dump of the same frame (the plain path), and a 10-minute
// session at the 200 Hz control rate written as a file and as a journal.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/scenario.hpp"
#include "recordings/session/atomic_file.hpp"
#include "recordings/session/journal.hpp"
#include "recordings/session/session.hpp"
#include "recordings/session/session_io.hpp"
#include "trainer/session/runner.hpp"

namespace {

// A real flight, repeated to 10 minutes of frames (120 000 at 200 Hz).
const pav::recordings::Session& tenMinutes() {
  static const auto session = [] {
    auto sc = pav::recordings::loadScenario(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json");
    auto s = pav::trainer::runSession(sc);
    const auto one = s.frames;
    s.frames.clear();
    for (std::size_t i = 0; s.frames.size() < 120000; ++i) {
      auto f = one[i % one.size()];
      f.tick = static_cast<std::int64_t>(s.frames.size()) * 5;
      f.t_s = static_cast<double>(s.frames.size()) / 200.0;
      s.frames.push_back(f);
    }
    return s;
  }();
  return session;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
nlohmann::json cmd(const pav::vehicle::Command& c) {
  return {
      {"roll", c.roll_rad}, {"pitch", c.pitch_rad}, {"yaw_rate", c.yaw_rate_radps}, {"thrust", c.thrust_n}};
}

void frameWriter(benchmark::State& state) {
  const auto& frames = tenMinutes().frames;
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const std::string out = pav::recordings::frameText(frames[i]);
    bytes += out.size();
    benchmark::DoNotOptimize(out);
    i = (i + 1) % frames.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["bytes/frame"] = static_cast<double>(bytes) / static_cast<double>(state.iterations());
}

void frameNlohmann(benchmark::State& state) {
  const auto& frames = tenMinutes().frames;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& f = frames[i];
    const nlohmann::json j = {
        {"tick", f.tick},
        {"t", f.t_s},
        {"position", vec(f.p_WB)},
        {"velocity", vec(f.v_WB_W)},
        {"attitude_rpy", vec(f.rpy_rad)},
        {"pilot", cmd(f.pilot)},
        {"avoidance", cmd(f.avoidance)},
        {"total", cmd(f.total)},
        {"pilot_raw", f.pilot_raw},
        {"pilot_connected", f.pilot_connected},
        {"sensor_valid", f.sensor_valid},
        {"f_rep", vec(f.F_rep_B)},
        {"f_capped", vec(f.F_capped_B)},
        {"n_points", f.n_points},
        {"n_in_soi", f.n_in_soi},
        {"n_nonfinite", f.n_nonfinite},
        {"closest_point", f.closest_point_m ? nlohmann::json(*f.closest_point_m) : nullptr},
        {"clearance", f.clearance_m ? nlohmann::json(*f.clearance_m) : nullptr},
        {"in_contact", f.in_contact}};
    auto out = j.dump();
    benchmark::DoNotOptimize(out);
    i = (i + 1) % frames.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The whole 10-minute session: serialised and written atomically (fsync, rename), as `fly --record` ends.
void sessionFile(benchmark::State& state) {
  const auto& s = tenMinutes();
  const auto path = (std::filesystem::temp_directory_path() / "pav_bench_session.json").string();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = pav::recordings::sessionJson(s);
    pav::recordings::writeFileAtomically(path, text);
    bytes = text.size();
  }
  std::filesystem::remove(path);
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["frames"] = static_cast<double>(s.frames.size());
}

// Serialisation alone, to split the file's cost between formatting and the disk.
void sessionText(benchmark::State& state) {
  const auto& s = tenMinutes();
  for (auto _ : state) {
    auto text = pav::recordings::sessionJson(s);
    benchmark::DoNotOptimize(text);
  }
}

// The same frames through the crash-safe journal (line writes every 0.5 s of simulated time).
void journal(benchmark::State& state) {
  const auto& s = tenMinutes();
  const auto path = (std::filesystem::temp_directory_path() / "pav_bench_session.json.journal").string();
  for (auto _ : state) {
    pav::recordings::Journal j(path, s);
    for (const auto& f : s.frames) j.frame(f);
    j.finishAndRemove();
  }
  state.counters["frames"] = static_cast<double>(s.frames.size());
}

}  // namespace

BENCHMARK(frameWriter)->Name("recording/frame_writer");
BENCHMARK(frameNlohmann)->Name("recording/frame_nlohmann_dom");
BENCHMARK(sessionFile)->Name("recording/session_10min_file")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(sessionText)->Name("recording/session_10min_text")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(journal)->Name("recording/session_10min_journal")->Unit(benchmark::kMillisecond)->Iterations(3);

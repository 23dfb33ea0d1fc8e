#include <cstdio>

#include "bench/ratio_reporter.hpp"

namespace pav::bench {

std::vector<Comparison>& comparisons() {
  static std::vector<Comparison> list = {
      {"field/simd_float", "field/scalar_double", "points", 500e6},
      {"field/sse2_float", "field/scalar_double", "points", 0.0},
      {"sim/headon_points", "sim/physics_only", "sim s", 500.0},
      {"recording/frame_writer", "recording/frame_nlohmann_dom", "frames", 0.0},
      // Frames per second; 66.7/s is the 15 ms a frame.
      {"stereo_frame/total", "stereo_frame/plain_total", "frame", 1000.0 / 15.0},
      {"stereo_frame/reproject_voxel", "stereo_frame/plain_reproject_voxel", "frame", 0.0},
      {"sim/headon_stereo_20hz", "sim/physics_only", "sim s", 2.0},
      // The 10 000-building tick within 2x of the 100-building one.
      {"sim/city_points", "sim/street_points", "ticks", 0.0, 0.5},
      // The haptic cue's stage (potential and ttc pass, law, packet) against the field on the same
      // tick.
      {"haptics/cue_tick", "haptics/field_tick", "ticks", 0.0},
      // The safety suite: the improved assist's encounters against the paper's (/1 vs /0), and one control
      // tick of the improved assist (sensor read included) against the paper's field on the same cloud.
      {"safety/encounters/1", "safety/encounters/0", "enc", 0.0},
      {"assist/tick_improved", "assist/tick_paper", "ticks", 0.0},
      {"assist/courtyard_improved", "assist/courtyard_paper", "ticks", 0.0},
      // The safety filter's encounters and tick (sensor read, constraints, QP) against the paper's
      // (target: within 3x of its cost, a ratio >= 0.33).
      {"safety/encounters/2", "safety/encounters/0", "enc", 0.0},
      {"assist/tick_filter", "assist/tick_paper", "ticks", 0.0, 0.33},
      {"assist/courtyard_filter", "assist/courtyard_paper", "ticks", 0.0, 0.33},
      // downtown-airways with traffic (targets 200x with points, 2x with stereo); the tick's growth
      // with the city and with traffic, against the smallest.
      {"airways/downtown/0", "sim/physics_only", "sim s", 200.0},
      {"airways/downtown/1", "sim/physics_only", "sim s", 2.0},
      {"airways/buildings/1024", "airways/buildings/100", "ticks", 0.0},
      {"airways/buildings/10000", "airways/buildings/100", "ticks", 0.0, 0.5},
      {"airways/traffic/10", "airways/traffic/0", "ticks", 0.0},
      {"airways/traffic/100", "airways/traffic/0", "ticks", 0.0},
      {"airways/traffic/1000", "airways/traffic/0", "ticks", 0.0},
      // Far traffic out of ODE, so 1 000 PAVs on the airways cost about what 10 do.
      {"airways/traffic/100", "airways/traffic/10", "ticks", 0.0},
      {"airways/traffic/1000", "airways/traffic/10", "ticks", 0.0},
      // The study scenario with conflicts, real time with the points sensor (sim s per wall s; target 1x).
      {"airways/dense_traffic", "sim/physics_only", "sim s", 1.0},
      // 10 000 sampled moving obstacles against one: only those near the vehicle cost a tick.
      {"sim/sampled_obstacles/10000", "sim/sampled_obstacles/1", "sim s", 0.0},
      // The same density of traffic over a growing area: the tick should not follow the PAVs' count.
      {"airways/traffic_area/100", "airways/traffic_area/10", "ticks", 0.0},
      {"airways/traffic_area/1000", "airways/traffic_area/10", "ticks", 0.0, 0.5},
      // A SAGAT probe's truth (brute force over every object) against one clearance query (the grid), in the
      // street and the city of 10 000: how many ticks' clearance a probe costs; and the city's against the
      // street's probe.
      {"sagat/probe_truth/2", "sagat/clearance/2", "calls", 0.0},
      {"sagat/probe_truth/100", "sagat/clearance/100", "calls", 0.0},
      {"sagat/probe_truth/100", "sagat/probe_truth/2", "calls", 0.0},
  };
  return list;
}

void RatioReporter::ReportRuns(const std::vector<Run>& runs) {
  ConsoleReporter::ReportRuns(runs);
  for (const auto& run : runs) {
    if (run.error_occurred) continue;
    const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
    if (run.run_type != Run::RT_Iteration && !median) continue;
    const std::string name = run.run_name.str();
    if (!median && from_median_[name]) continue;
    const auto it = run.counters.find("rate");
    const auto items = run.counters.find("items_per_second");
    if (it == run.counters.end() && items == run.counters.end()) continue;
    rate_[name] = it != run.counters.end() ? it->second : items->second;
    from_median_[name] = median;
  }
}

void RatioReporter::Finalize() {
  ConsoleReporter::Finalize();
  std::printf("\n%-34s %16s %16s %9s %8s\n", "candidate vs baseline (same run)", "candidate /s",
              "baseline /s", "ratio", "target");
  for (const auto& c : comparisons()) {
    for (const auto& [name, rate] : rate_) {
      if (name.rfind(c.candidate, 0) != 0) continue;
      const std::string suffix = name.substr(c.candidate.size());
      if (!suffix.empty() && suffix.front() != '/') continue;  // "traffic/10" is not "traffic/100"
      auto base = rate_.find(c.baseline + suffix);
      if (base == rate_.end()) base = rate_.find(c.baseline);  // one baseline for all sizes
      const char* target = c.target > 0 ? (rate >= c.target ? "met" : "MISSED") : "-";
      if (c.target_ratio > 0) {
        target = base == rate_.end() ? "-" : rate / base->second >= c.target_ratio ? "met" : "MISSED";
      }
      const std::string shown = name + (from_median_[name] ? " (median)" : "");
      if (base == rate_.end()) {  // the baseline was filtered out of this run
        std::printf("%-34s %12.4g %-3s %16s %9s %8s\n", shown.c_str(), rate, c.unit.c_str(), "-", "-",
                    target);
        continue;
      }
      std::printf("%-34s %12.4g %-3s %12.4g %-3s %8.2fx %8s\n", shown.c_str(), rate, c.unit.c_str(),
                  base->second, c.unit.c_str(), rate / base->second, target);
    }
  }
}

}  // namespace pav::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  pav::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

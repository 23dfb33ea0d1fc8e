// A console reporter that also prints, after the run, each benchmark's
// throughput as a ratio to its baseline measured in the same run.
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace pav::bench {

/// One comparison: "candidate" against "baseline" (benchmark names without the /arg suffix).
struct Comparison {
  std::string candidate;
  std::string baseline;
  std::string unit;           // what items are, e.g. "points"
  double target = 0.0;        // items/s the issue asks for at the largest size (0: none)
  double target_ratio = 0.0;  // or the least candidate/baseline ratio it asks for (0: none)
};

/// Registers comparisons; main() in bench_main.cpp prints them.
std::vector<Comparison>& comparisons();

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  // Full name (without an aggregate's suffix) -> items per second, or the "rate" counter. With
  // --benchmark_repetitions the median stands for the benchmark; otherwise its one run.
  std::map<std::string, double> rate_;
  std::map<std::string, bool> from_median_;
};

}  // namespace pav::bench

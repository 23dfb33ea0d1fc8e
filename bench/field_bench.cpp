// Field throughput: the SIMD cloud path against the plain double loop, same run.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "avoidance/field.hpp"
#include "avoidance/field_kernel.hpp"
#include "bench/ratio_reporter.hpp"

namespace {

std::vector<Eigen::Vector3f> makeCloud(std::size_t n) {
  // Points in a 12 m cube around the vehicle: about a quarter fall inside the default FOV and SOI.
  std::mt19937_64 engine(42);
  std::vector<Eigen::Vector3f> cloud(n);
  for (auto& p : cloud) {
    for (int k = 0; k < 3; ++k)
      p[k] = static_cast<float>(static_cast<double>(engine() >> 11) * 0x1.0p-53 * 12.0 - 6.0);
    p.x() += 4.0f;
  }
  return cloud;
}

template <bool kFast>
void fieldThroughput(benchmark::State& state) {
  const auto cloud = makeCloud(static_cast<std::size_t>(state.range(0)));
  const pav::avoidance::FieldParams params;
  const Eigen::Vector3d v_WB_B(2.0, 0.1, -0.2);
  for (auto _ : state) {
    auto out = kFast ? pav::avoidance::cloudField(params, cloud, v_WB_B)
                     : pav::avoidance::cloudFieldReference(params, cloud, v_WB_B);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// The SSE2 build of the kernel, which machines without AVX2 run.
void fieldSse2(benchmark::State& state) {
  const auto cloud = makeCloud(static_cast<std::size_t>(state.range(0)));
  const pav::avoidance::detail::KernelParams k{2.0f,  0.1f,   -0.2f,  20.0f,  0.2f, 0.1f, 5.0f,
                                               1e-3f, 1e-12f, 0.656f, 0.755f, 0.8f, 0.6f, true};
  for (auto _ : state) {
    pav::avoidance::detail::KernelSums sums;
    pav::avoidance::detail::cloudKernelSse2(k, cloud.data()->data(), cloud.size(), sums);
    benchmark::DoNotOptimize(sums);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(fieldSse2)->Name("field/sse2_float")->Arg(1000)->Arg(100000)->Arg(1000000);
BENCHMARK(fieldThroughput<false>)->Name("field/scalar_double")->Arg(1000)->Arg(100000)->Arg(1000000);
BENCHMARK(fieldThroughput<true>)->Name("field/simd_float")->Arg(1000)->Arg(100000)->Arg(1000000);

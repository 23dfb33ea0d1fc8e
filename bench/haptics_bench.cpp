// The haptic cue's cost per control tick against the field's on the same tick, and the UDP stream held at
// 200 Hz and 1 kHz on loopback with the reference receiver (the haptics figures).
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <Eigen/Core>
#include <atomic>
#include <optional>
#include <thread>
#include <vector>

#include "avoidance/converter.hpp"
#include "avoidance/field.hpp"
#include "core/random.hpp"
#include "haptics/law.hpp"
#include "haptics/packet.hpp"
#include "haptics/receiver.hpp"
#include "haptics/udp.hpp"

namespace {

using namespace pav;

// The head-on tick inside the SOI: a 2 m cube of N seeded points 2 m ahead, the vehicle at 1 m/s toward it.
struct Tick {
  std::vector<Eigen::Vector3f> points_B;
  Eigen::Vector3d v_WB_B{1.0, 0.0, 0.0};
  avoidance::FieldParams field;
  explicit Tick(std::size_t n) {
    core::Rng rng(1);
    points_B.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      points_B.emplace_back(static_cast<float>(2.0 + 2.0 * rng.uniform()),
                            static_cast<float>(-1.0 + 2.0 * rng.uniform()),
                            static_cast<float>(-0.5 + 2.0 * rng.uniform()));
    }
  }
};

// Baseline: stages 2 and 3 of the tick, the field (eq 13) and the converter.
void fieldTick(benchmark::State& state) {
  const Tick tick(static_cast<std::size_t>(state.range(0)));
  const avoidance::ConverterParams conv;
  for (auto _ : state) {
    const auto cloud = avoidance::cloudField(tick.field, tick.points_B, tick.v_WB_B);
    benchmark::DoNotOptimize(avoidance::convert(conv, cloud.force_total_B));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Candidate: stage 4 on the same tick, as the haptics component runs it: the potential and time to collision
// over the cloud, the law with its shaping, the packet built and encoded.
void cueTick(benchmark::State& state) {
  const Tick tick(static_cast<std::size_t>(state.range(0)));
  const auto cloud = avoidance::cloudField(tick.field, tick.points_B, tick.v_WB_B);
  haptics::HapticsParams p;
  p.law = haptics::Law::kStiffness;  // reads the potential: the pass over the cloud
  haptics::HapticLaw law(p);
  std::uint32_t seq = 0;
  for (auto _ : state) {
    const auto s = haptics::summarizeField(tick.field, tick.points_B, {}, tick.v_WB_B);
    haptics::CueInput in;
    in.F_rep_B = cloud.force_total_B;
    in.potential = s.potential;
    in.ttc_s = s.ttc_s;
    const auto cue = law.step(in, 0.005);
    benchmark::DoNotOptimize(haptics::encode(haptics::packetFor(cue, p, 1.0, seq++)));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// The same with nothing in the SOI: the law and the packet only (the component skips the pass over the
// cloud).
void cueTickOutside(benchmark::State& state) {
  haptics::HapticsParams p;
  p.law = haptics::Law::kForce;
  haptics::HapticLaw law(p);
  std::uint32_t seq = 0;
  for (auto _ : state) {
    const auto cue = law.step(haptics::CueInput{}, 0.005);
    benchmark::DoNotOptimize(haptics::encode(haptics::packetFor(cue, p, 1.0, seq++)));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// A stream of packets paced at rate_hz for 2 s to a loopback listener (haptics::Receiver on a UdpReceiver).
void stream(benchmark::State& state) {
  const int rate_hz = static_cast<int>(state.range(0));
  const double seconds = 2.0;
  const int n = static_cast<int>(rate_hz * seconds);
  int port = 41000 + static_cast<int>(::getpid() % 10000);
  std::optional<haptics::UdpReceiver> rx;
  for (; !rx; ++port) {
    try {
      rx.emplace("127.0.0.1", port, "--port");
    } catch (const std::invalid_argument&) {
    }
  }
  --port;
  for (auto _ : state) {
    haptics::Receiver r;
    haptics::UdpSender tx({"127.0.0.1", port}, "--haptics-udp");
    std::atomic<bool> sent = false;
    std::thread sender([&] {
      timespec next{};
      clock_gettime(CLOCK_MONOTONIC, &next);
      const long period_ns = 1000000000L / rate_hz;
      for (int i = 0; i <= n; ++i) {
        haptics::Packet p;
        p.flags = haptics::kFlagValid | (i == n ? haptics::kFlagSessionEnd : 0);
        p.sequence = static_cast<std::uint32_t>(i);
        p.sim_time_s = static_cast<double>(i) / rate_hz;
        p.send_time_ns = haptics::realtimeNs();
        tx.send(haptics::encode(p));
        next.tv_nsec += period_ns;
        if (next.tv_nsec >= 1000000000L) {
          next.tv_nsec -= 1000000000L;
          ++next.tv_sec;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      }
      sent = true;
    });
    std::vector<std::uint8_t> buf(2048);
    double first = 0, last = 0;
    while (!r.stats().session_end) {
      const auto got = rx->receive(buf, 0.5);
      if (!got) {
        if (sent) break;  // the end packet itself was lost
        continue;
      }
      const double now = haptics::monotonicS();
      if (r.offer(std::span(buf.data(), std::min(*got, buf.size())), now, haptics::realtimeNs()) ==
          haptics::Receiver::Verdict::kAccepted) {
        if (r.stats().accepted == 1) first = now;
        last = now;
      }
    }
    sender.join();
    const auto& st = r.stats();
    state.counters["held_hz"] = st.accepted > 1 ? static_cast<double>(st.accepted - 1) / (last - first) : 0.0;
    state.counters["sent"] = n + 1;
    state.counters["accepted"] = static_cast<double>(st.accepted);
    state.counters["lost"] = static_cast<double>(n + 1 - st.accepted);
    state.counters["latency_us"] = r.latency_s().value_or(0.0) * 1e6;
  }
}

}  // namespace

BENCHMARK(fieldTick)->Name("haptics/field_tick")->Arg(500)->Arg(10000);
BENCHMARK(cueTick)->Name("haptics/cue_tick")->Arg(500)->Arg(10000);
BENCHMARK(cueTickOutside)->Name("haptics/cue_tick_outside_soi");
BENCHMARK(stream)
    ->Name("haptics/stream_hz")
    ->Arg(200)
    ->Arg(1000)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

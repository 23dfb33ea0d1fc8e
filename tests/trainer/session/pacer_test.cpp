#include "trainer/session/pacer.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

TEST_CASE("real-time pacer: waits for the wall clock, re-anchors after a stall", "[functional]") {
  using Clock = std::chrono::steady_clock;
  pav::trainer::RealTimePacer pacer;
  const auto t0 = Clock::now();
  for (int k = 0; k <= 40; ++k) pacer(k * 0.005);  // 0.2 s of simulated time at 200 Hz
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  CHECK(wall >= 0.2);
  CHECK(wall < 0.35);
  CHECK(pacer.overruns() == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // a stall: the loop was busy
  pacer(0.205);
  CHECK(pacer.overruns() == 1);
  const auto t1 = Clock::now();
  pacer(0.255);  // after re-anchoring, real time again rather than a burst
  CHECK(std::chrono::duration<double>(Clock::now() - t1).count() >= 0.045);
  pav::trainer::RealTimePacer fast(10.0);
  const auto t2 = Clock::now();
  fast(0.0);
  fast(1.0);  // 1 simulated second at 10x
  CHECK(std::chrono::duration<double>(Clock::now() - t2).count() == Approx(0.1).margin(0.05));
}

// The reference receiver against a hostile stream (review 2026-12-22 N6/N19): a sequence window
// that one forged datagram cannot move, a bounded clock check, reserved bits refused, and a fade-out on the
// receiver's own clock that no packet can stretch; then `pavtrainer haptics listen` on a real UDP socket.
#include "haptics/receiver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "haptics/packet.hpp"
#include "haptics/test_packets.hpp"

namespace {

using namespace pav::haptics;

Packet genuine(std::uint32_t seq, double t) {
  Packet p = pav::test::forcePacket(seq, t);
  p.force_n = {1.0f, 0.5f, 0.0f};
  return p;
}

// A packet's bytes with byte `at` replaced and the CRC made good again: what a forger can send.
std::array<std::uint8_t, kPacketSize> forged(const Packet& p, std::size_t at, std::uint8_t value) {
  auto b = encode(p);
  b[at] = value;
  const auto crc = crc32(std::span(b.data(), 68));
  for (int i = 0; i < 4; ++i) b[68 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return b;
}

}  // namespace

TEST_CASE("receiver: one forged sequence 2^32-1 does not blind it to the genuine stream", "[unit]") {
  Receiver r;
  for (std::uint32_t i = 0; i < 5; ++i)
    REQUIRE(r.offer(encode(genuine(i, i * 0.005)), i * 0.005, 0) == Receiver::Verdict::kAccepted);
  CHECK(r.offer(encode(genuine(0xffffffffu, 0.0)), 0.026, 0) == Receiver::Verdict::kOutOfOrder);
  for (std::uint32_t i = 5; i < 54; ++i)
    REQUIRE(r.offer(encode(genuine(i, i * 0.005)), i * 0.005 + 0.001, 0) == Receiver::Verdict::kAccepted);
  Packet end = genuine(54, 0.27);
  end.flags = kFlagValid | kFlagSessionEnd;
  CHECK(r.offer(encode(end), 0.271, 0) == Receiver::Verdict::kAccepted);
  CHECK(r.stats().session_end);
  CHECK(r.stats().out_of_order == 1);
  CHECK(r.stats().lost == 0);
  CHECK(r.stats().resyncs == 0);
}

TEST_CASE("receiver: a stream that really jumps past the window is followed after one packet", "[unit]") {
  Receiver r;
  r.offer(encode(genuine(0, 0.0)), 0.0, 0);
  r.offer(encode(genuine(1, 0.005)), 0.005, 0);
  // 5000 packets lost (a long outage): the first after it is held back, the next confirms the jump.
  CHECK(r.offer(encode(genuine(5002, 25.01)), 25.01, 0) == Receiver::Verdict::kOutOfOrder);
  CHECK(r.offer(encode(genuine(5003, 25.015)), 25.015, 0) == Receiver::Verdict::kAccepted);
  CHECK(r.offer(encode(genuine(5004, 25.02)), 25.02, 0) == Receiver::Verdict::kAccepted);
  CHECK(r.stats().resyncs == 1);
  // Late and duplicated packets still never resynchronise it.
  CHECK(r.offer(encode(genuine(5003, 25.015)), 25.021, 0) == Receiver::Verdict::kOutOfOrder);
  CHECK(r.offer(encode(genuine(5001, 25.005)), 25.022, 0) == Receiver::Verdict::kOutOfOrder);
  CHECK(r.offer(encode(genuine(5005, 25.025)), 25.025, 0) == Receiver::Verdict::kAccepted);
  // Sequences wrap modulo 2^32 inside the window.
  Receiver w;
  w.offer(encode(genuine(0xfffffffeu, 0.0)), 0.0, 0);
  CHECK(w.offer(encode(genuine(0xffffffffu, 0.005)), 0.005, 0) == Receiver::Verdict::kAccepted);
}

TEST_CASE("receiver: a send time in the future is refused and counted, never a negative latency", "[unit]") {
  Receiver r(ReceiverOptions{10, 0.25});
  const std::uint64_t now_ns = 1'800'000'000'000'000'000ull;
  Packet p = genuine(0, 0.0);
  p.send_time_ns = now_ns - 2'000'000;  // 2 ms ago
  CHECK(r.offer(encode(p), 0.0, now_ns) == Receiver::Verdict::kAccepted);
  Packet future = genuine(1, 0.005);
  future.send_time_ns = now_ns + 3'600'000'000'000ull;  // an hour ahead
  CHECK(r.offer(encode(future), 0.005, now_ns) == Receiver::Verdict::kFuture);
  Packet skew = genuine(1, 0.005);
  skew.send_time_ns = now_ns + 1'000'000;  // 1 ms ahead: clocks of two hosts, within max_age
  CHECK(r.offer(encode(skew), 0.005, now_ns) == Receiver::Verdict::kAccepted);
  CHECK(r.stats().future == 1);
  CHECK(r.stats().accepted == 2);
  REQUIRE(r.latency_s());
  CHECK(*r.latency_s() >= -0.25);
}

TEST_CASE("receiver: reserved flag bits and the reserved byte are refused as malformed", "[unit]") {
  for (std::uint16_t bit = 4; bit < 16; ++bit) {
    Packet p = genuine(0, 0.0);
    p.flags = static_cast<std::uint16_t>(kFlagValid | (1u << bit));
    DecodeError e = DecodeError::kNone;
    CHECK_FALSE(decode(encode(p), &e));
    CHECK(e == DecodeError::kReserved);
  }
  DecodeError e = DecodeError::kNone;
  CHECK_FALSE(decode(forged(genuine(0, 0.0), 13, 1), &e));
  CHECK(e == DecodeError::kReserved);
  Receiver r;
  Packet p = genuine(0, 0.0);
  p.flags = kFlagValid | 0x8000;
  CHECK(r.offer(encode(p), 0.0, 0) == Receiver::Verdict::kMalformed);
  CHECK(r.stats().malformed == 1);
  CHECK(r.stats().accepted == 0);
}

TEST_CASE("receiver: the output fades on the receiver's clock whatever the stream's sim_time says",
          "[unit]") {
  for (const double jump : {1e308, 3600.0, 1e-300}) {
    INFO("sim_time step " << jump);
    Receiver r(ReceiverOptions{10, 0.25});
    r.offer(encode(genuine(0, 0.0)), 100.000, 0);
    r.offer(encode(genuine(1, jump)), 100.005, 0);
    REQUIRE(r.period_s());
    CHECK(*r.period_s() == Approx(0.005));
    CHECK(r.output(100.008).fade == 1.0);
    CHECK(r.output(100.005 + 0.005 * 6).fade == Approx(0.5));
    CHECK(r.output(100.005 + 0.06).fade == 0.0);  // N + 1 periods
    CHECK(r.output(102.0).packet.force_n[0] == 0.0f);
  }
  // A stream that arrives slowly still fades within (N + 1) x 0.1 s; one faster than 1 kHz after N + 1 ms.
  Receiver slow;
  slow.offer(encode(genuine(0, 0.0)), 0.0, 0);
  slow.offer(encode(genuine(1, 0.005)), 5.0, 0);
  CHECK(*slow.period_s() == kMaxPeriodS);
  CHECK(slow.output(5.0 + 11 * kMaxPeriodS + 1e-9).fade == 0.0);
  Receiver fast;
  fast.offer(encode(genuine(0, 0.0)), 0.0, 0);
  fast.offer(encode(genuine(1, 0.005)), 1e-6, 0);
  CHECK(*fast.period_s() == kMinPeriodS);
}

#ifdef PAV_TRAINER_EXE
namespace {

int freeUdpPort() {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(s);
  return ntohs(a.sin_port);
}

std::uint64_t realtimeNow() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

TEST_CASE("haptics listen: a forged sequence, a future send time and reserved bits on a real socket",
          "[functional]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pav_receiver_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string out = (dir / "listen.jsonl").string();
  const int port = freeUdpPort();
  const std::string cmd = std::string("timeout -s KILL 30 ") + PAV_TRAINER_EXE + " haptics listen --port " +
                          std::to_string(port) + " --json --timeout 10 >" + out + " 2>&1";
  std::thread listener([&] {
    const int rc = std::system(cmd.c_str());
    std::ofstream(out + ".rc") << (WIFEXITED(rc) ? WEXITSTATUS(rc) : -1);
  });
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto send = [&](std::span<const std::uint8_t> b) {
    ::sendto(s, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  };
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the listener binds
  std::uint32_t seq = 0;
  const auto next = [&] {
    Packet p = genuine(seq, seq * 0.005);
    p.send_time_ns = realtimeNow();
    ++seq;
    return encode(p);
  };
  for (int i = 0; i < 5; ++i) send(next());
  send(encode(genuine(0xffffffffu, 1e308)));  // forged: sequence 2^32 - 1
  Packet future = genuine(seq, 0.0);
  future.send_time_ns = realtimeNow() + 3'600'000'000'000ull;  // an hour ahead
  send(encode(future));
  Packet reserved = genuine(seq, 0.0);
  reserved.flags = kFlagValid | 0x0100;
  send(encode(reserved));
  for (int i = 0; i < 45; ++i) send(next());
  Packet end = genuine(seq, 1e308);  // a sim_time the report prints in 9 significant digits, not 309
  end.flags = kFlagValid | kFlagSessionEnd;
  end.send_time_ns = realtimeNow();
  send(encode(end));
  listener.join();
  ::close(s);
  std::stringstream text;
  text << std::ifstream(out).rdbuf();
  std::stringstream rc;
  rc << std::ifstream(out + ".rc").rdbuf();
  INFO(text.str());
  CHECK(rc.str() == "0");  // ended by the genuine session end, not the timeout
  const std::string all = text.str();
  const auto last = all.substr(all.rfind('{'));
  CHECK_THAT(last, Catch::Contains("\"ended_by\": \"session end\"") && Catch::Contains("\"accepted\": 51,") &&
                       Catch::Contains("\"out_of_order\": 1,") && Catch::Contains("\"future\": 1,") &&
                       Catch::Contains("\"malformed\": 1,") && Catch::Contains("\"lost\": 0,") &&
                       Catch::Contains("\"sim_time_s\": 1e+308,"));
  CHECK(last.size() < 1000);
  fs::remove_all(dir);
}
#endif

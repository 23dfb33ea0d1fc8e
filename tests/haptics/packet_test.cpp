// The UDP packet (format of haptics/README.md) and the reference receiver's bookkeeping and fade.
#include "haptics/packet.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "haptics/receiver.hpp"
#include "haptics/test_packets.hpp"

namespace {

using namespace pav::haptics;

Packet sample(std::uint32_t seq, double t) {
  Packet p = pav::test::forcePacket(seq, t);
  p.force_n = {-1.5f, 0.25f, 2.0f};
  p.torque_nm = {0.1f, -0.2f, 0.0f};
  p.stiffness_npm = 120.0f;
  p.damping_nspm = 2.0f;
  p.vibration = 0.5f;
  return p;
}

}  // namespace

TEST_CASE("CRC-32 is IEEE 802.3's (the check value of \"123456789\")", "[unit]") {
  const char* text = "123456789";
  const auto* b = reinterpret_cast<const std::uint8_t*>(text);
  CHECK(crc32(std::span(b, 9)) == 0xCBF43926u);
  CHECK(crc32({}) == 0u);
}

TEST_CASE("packet: the layout of the spec, little-endian, and back", "[unit]") {
  const auto bytes = encode(sample(7, 1.25));
  REQUIRE(bytes.size() == 72);
  CHECK(std::memcmp(bytes.data(), "PAVH", 4) == 0);
  CHECK(bytes[4] == 1);  // version 1, LE
  CHECK(bytes[5] == 0);
  CHECK(bytes[6] == (kFlagValid | kFlagActive));
  CHECK(bytes[8] == 7);   // sequence
  CHECK(bytes[12] == 1);  // law force
  CHECK(bytes[14] == 72);
  double t = 0;
  std::memcpy(&t, &bytes[16], 8);  // this host is little-endian (x86-64), like the wire
  CHECK(t == 1.25);
  float fx = 0;
  std::memcpy(&fx, &bytes[32], 4);
  CHECK(fx == -1.5f);
  std::uint32_t crc = 0;
  std::memcpy(&crc, &bytes[68], 4);
  CHECK(crc == crc32(std::span(bytes.data(), 68)));
  const auto p = decode(bytes);
  REQUIRE(p);
  CHECK(p->sequence == 7);
  CHECK(p->force_n == std::array<float, 3>{-1.5f, 0.25f, 2.0f});
  CHECK(p->stiffness_npm == 120.0f);
  CHECK(p->vibration == 0.5f);
}

TEST_CASE("packet: a non-finite value is never sent: it clears the valid flag", "[unit]") {
  Packet p = sample(1, 0.0);
  p.force_n[1] = std::nanf("");
  p.stiffness_npm = INFINITY;
  const auto q = decode(encode(p));
  REQUIRE(q);
  CHECK((q->flags & kFlagValid) == 0);
  CHECK(q->force_n[1] == 0.0f);
  CHECK(q->stiffness_npm == 0.0f);
}

TEST_CASE("packet: a corrupted byte, a wrong size or version is refused", "[unit]") {
  auto bytes = encode(sample(3, 0.5));
  DecodeError e = DecodeError::kNone;
  for (std::size_t i = 0; i < 68; i += 5) {
    auto bad = bytes;
    bad[i] ^= 0x10;
    CHECK_FALSE(decode(bad, &e));
  }
  auto flip = bytes;
  flip[40] ^= 0x01;
  CHECK_FALSE(decode(flip, &e));
  CHECK(e == DecodeError::kChecksum);
  CHECK_FALSE(decode(std::span(bytes.data(), 71), &e));
  CHECK(e == DecodeError::kSize);
}

TEST_CASE("receiver: rejects bad checksums, late and stale packets, counts losses", "[unit]") {
  Receiver r;
  const std::uint64_t now_ns = 1'000'000'000'000ull;
  auto offer = [&](Packet p, double arrival, std::uint64_t age_ns = 1'000'000) {
    p.send_time_ns = now_ns;
    return r.offer(encode(p), arrival, now_ns + age_ns);
  };
  CHECK(offer(sample(0, 0.000), 0.000) == Receiver::Verdict::kAccepted);
  CHECK(offer(sample(1, 0.005), 0.005) == Receiver::Verdict::kAccepted);
  CHECK(offer(sample(4, 0.020), 0.020) == Receiver::Verdict::kAccepted);  // 2 and 3 lost
  CHECK(offer(sample(3, 0.015), 0.021) == Receiver::Verdict::kOutOfOrder);
  CHECK(offer(sample(4, 0.020), 0.022) == Receiver::Verdict::kOutOfOrder);          // a duplicate
  CHECK(offer(sample(5, 0.025), 0.025, 400'000'000) == Receiver::Verdict::kStale);  // 0.4 s old
  auto bad = encode(sample(6, 0.030));
  bad[33] ^= 0x80;
  CHECK(r.offer(bad, 0.030, now_ns) == Receiver::Verdict::kBadChecksum);
  const auto& s = r.stats();
  CHECK(s.datagrams == 7);
  CHECK(s.accepted == 3);
  CHECK(s.lost == 2);
  CHECK(s.out_of_order == 2);
  CHECK(s.stale == 1);
  CHECK(s.bad_checksum == 1);
  CHECK(r.period_s().value() == Approx(0.005));
  CHECK(r.latency_s().value() == Approx(0.001));
}

TEST_CASE("receiver: the output fades to zero over fade_periods missed periods", "[unit]") {
  Receiver r(ReceiverOptions{10, 0.25});
  r.offer(encode(sample(0, 0.000)), 10.000, 0);
  r.offer(encode(sample(1, 0.005)), 10.005, 0);
  CHECK(r.output(10.008).fade == 1.0);             // the next one is not due yet
  const auto half = r.output(10.005 + 0.005 * 6);  // 5 periods overdue
  CHECK(half.fade == Approx(0.5));
  CHECK(half.packet.force_n[0] == Approx(-0.75f));
  CHECK(r.output(10.005 + 0.005 * 11.01).fade == 0.0);
  CHECK(r.output(10.005 + 0.005 * 11.01).packet.stiffness_npm == 0.0f);
  // A fresh packet restores it; the session-end packet zeroes it at once.
  r.offer(encode(sample(2, 0.010)), 10.2, 0);
  CHECK(r.output(10.2).fade == 1.0);
  Packet end = sample(3, 0.015);
  end.flags = kFlagValid | kFlagSessionEnd;
  r.offer(encode(end), 10.205, 0);
  CHECK(r.output(10.205).fade == 0.0);
  CHECK(r.stats().session_end);
}

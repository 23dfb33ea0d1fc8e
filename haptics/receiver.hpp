// The reference receiver of the haptic stream: what a device bridge must do with the packets
// (haptics/README.md). Pure logic, time as an argument: offer() each datagram with its arrival time, output()
// the value to drive the device with now. `pavtrainer haptics listen` wraps it around a UDP socket.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <span>

#include "haptics/packet.hpp"

namespace pav::haptics {

struct ReceiverOptions {
  int fade_periods = 10;    // output fades linearly to zero over this many missed periods (libbarrett: 10)
  double max_age_s = 0.25;  // a packet sent longer ago than this (send time vs arrival) is stale; one sent
                            // more than this in the future is refused too (a clock that cannot be right)
  std::uint32_t sequence_window = 1000;  // a packet is in order when 1..window sequence numbers ahead
};

/// The bounds of the period P the fade counts in (seconds of the receiver's own clock): a stream that
/// arrives faster than 1 kHz still fades after N + 1 ms, and no stream (nor a forged one) can stretch a
/// period beyond 0.1 s.
inline constexpr double kMinPeriodS = 0.001, kMaxPeriodS = 0.1;

struct ReceiverStats {
  std::int64_t datagrams = 0;     // everything that arrived
  std::int64_t accepted = 0;      // decoded, in order, fresh
  std::int64_t bad_checksum = 0;  // CRC-32 mismatch
  std::int64_t malformed = 0;     // wrong size, magic, version, or a non-finite value
  std::int64_t stale = 0;         // older than max_age at arrival
  std::int64_t future = 0;        // sent more than max_age after its arrival (a wrong or forged send time)
  std::int64_t out_of_order = 0;  // sequence not 1..window after the last accepted one (late, duplicate,
                                  // or a jump: two consecutive packets past the window resynchronise)
  std::int64_t resyncs = 0;       // jumps past the window accepted (the second packet confirmed the first)
  std::int64_t lost = 0;          // sequence numbers skipped between accepted packets
  bool session_end = false;       // the session-end packet was accepted
};

/// What the device should output now.
struct ReceiverOutput {
  Packet packet;        // the last accepted packet, its values scaled by fade
  double fade = 0.0;    // 1: fresh; 0: silent for fade_periods periods, invalid, ended, or nothing yet
  double missed = 0.0;  // periods overdue since the last accepted packet
};

class Receiver {
 public:
  enum class Verdict { kAccepted, kBadChecksum, kMalformed, kStale, kFuture, kOutOfOrder };

  explicit Receiver(const ReceiverOptions& options = {});
  /// One datagram that arrived at arrival_s (a monotonic clock, s) and arrival_realtime_ns (the wall clock,
  /// for the stale test and the latency estimate; 0: skip both).
  Verdict offer(std::span<const std::uint8_t> bytes, double arrival_s, std::uint64_t arrival_realtime_ns);
  /// The output at now_s (same clock as arrival_s).
  ReceiverOutput output(double now_s) const;

  const ReceiverStats& stats() const { return stats_; }
  /// The stream's period on the receiver's own clock: the median arrival interval per sequence step over
  /// the last 32 accepted packets, within [kMinPeriodS, kMaxPeriodS]. Nothing in a packet (its sim_time)
  /// sets it, so the fade-out is the receiver's own watchdog.
  std::optional<double> period_s() const;
  /// Accepted packets per second of arrival time over the last second.
  double rate_hz() const;
  /// The share of sequence numbers lost: lost / (lost + accepted).
  double loss() const;
  /// Median of (arrival - send) wall-clock time over the last 200 accepted packets with a send time.
  std::optional<double> latency_s() const;

 private:
  ReceiverOptions options_;
  ReceiverStats stats_;
  std::optional<Packet> last_;
  double last_arrival_s_ = 0.0;
  std::deque<double> intervals_;          // arrival interval per sequence step, s, the last 32
  std::optional<std::uint32_t> pending_;  // a packet past the window: the next one may confirm the jump
  std::deque<double> arrivals_;           // accepted arrival times, the last second
  std::deque<double> latencies_;          // s
};

}  // namespace pav::haptics

#include "haptics/receiver.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pav::haptics {

Receiver::Receiver(const ReceiverOptions& options) : options_(options) {}

Receiver::Verdict Receiver::offer(std::span<const std::uint8_t> bytes, double arrival_s,
                                  std::uint64_t arrival_realtime_ns) {
  ++stats_.datagrams;
  DecodeError error = DecodeError::kNone;
  const auto p = decode(bytes, &error);
  if (!p) {
    if (error == DecodeError::kChecksum) {
      ++stats_.bad_checksum;
      return Verdict::kBadChecksum;
    }
    ++stats_.malformed;
    return Verdict::kMalformed;
  }
  // The clock check first: a stale or impossible packet neither advances nor resynchronises the sequence.
  std::optional<double> age;
  if (arrival_realtime_ns != 0 && p->send_time_ns != 0) {
    age = (static_cast<double>(arrival_realtime_ns) - static_cast<double>(p->send_time_ns)) * 1e-9;
    if (*age > options_.max_age_s) {
      ++stats_.stale;
      return Verdict::kStale;
    }
    if (*age < -options_.max_age_s) {
      ++stats_.future;
      return Verdict::kFuture;
    }
  }
  // Sequence 0 after others starts a new stream (the trainer started a new session): forget the old one.
  bool restart = last_ && p->sequence == 0 && last_->sequence != 0;
  std::uint32_t ahead = 0;  // mod 2^32: a sequence that wrapped is still ahead
  if (last_ && !restart) {
    ahead = p->sequence - last_->sequence;
    if (ahead == 0 || ahead > options_.sequence_window) {
      // Late, duplicated, or a jump. One datagram far ahead (a forged 2^32 - 1) must not blind the receiver
      // to the genuine stream; a stream that really jumped (a long outage, a sender restarted mid-count) is
      // followed by its next packet, which confirms it.
      const std::uint32_t behind = last_->sequence - p->sequence;
      const bool far = behind >= options_.sequence_window;
      const bool confirms = far && pending_ && p->sequence - *pending_ >= 1 &&
                            p->sequence - *pending_ <= options_.sequence_window;
      if (!confirms) {
        if (far) pending_ = p->sequence;
        ++stats_.out_of_order;
        return Verdict::kOutOfOrder;
      }
      ++stats_.resyncs;
      restart = true;
    }
  }
  if (age) {
    latencies_.push_back(*age);
    if (latencies_.size() > 200) latencies_.pop_front();
  }
  pending_.reset();
  if (last_ && !restart) {
    stats_.lost += ahead - 1;
    const double dt = (arrival_s - last_arrival_s_) / static_cast<double>(ahead);
    if (std::isfinite(dt) && dt >= 0.0) {
      intervals_.push_back(dt);
      if (intervals_.size() > 32) intervals_.pop_front();
    }
  }
  if (restart) stats_.session_end = false;
  if (p->flags & kFlagSessionEnd) stats_.session_end = true;
  last_ = *p;
  last_arrival_s_ = arrival_s;
  ++stats_.accepted;
  arrivals_.push_back(arrival_s);
  while (!arrivals_.empty() && arrivals_.front() < arrival_s - 1.0) arrivals_.pop_front();
  return Verdict::kAccepted;
}

ReceiverOutput Receiver::output(double now_s) const {
  ReceiverOutput out;
  if (!last_) return out;
  out.packet = *last_;
  // Until a second packet gives the period, one silent period is what a 200 Hz stream would have.
  const double period = period_s().value_or(0.005);
  out.missed = std::max(0.0, (now_s - last_arrival_s_) / period - 1.0);
  const bool usable = (last_->flags & kFlagValid) && !(last_->flags & kFlagSessionEnd);
  out.fade = usable ? std::clamp(1.0 - out.missed / options_.fade_periods, 0.0, 1.0) : 0.0;
  const auto f = static_cast<float>(out.fade);
  for (auto& v : out.packet.force_n) v *= f;
  for (auto& v : out.packet.torque_nm) v *= f;
  out.packet.stiffness_npm *= f;
  out.packet.damping_nspm *= f;
  out.packet.vibration *= f;
  return out;
}

std::optional<double> Receiver::period_s() const {
  if (intervals_.empty()) return std::nullopt;
  std::vector<double> v(intervals_.begin(), intervals_.end());
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return std::clamp(v[v.size() / 2], kMinPeriodS, kMaxPeriodS);
}

double Receiver::rate_hz() const {
  if (arrivals_.size() < 2) return 0.0;
  const double span = arrivals_.back() - arrivals_.front();
  return span > 0.0 ? static_cast<double>(arrivals_.size() - 1) / span : 0.0;
}

double Receiver::loss() const {
  const auto total = stats_.lost + stats_.accepted;
  return total > 0 ? static_cast<double>(stats_.lost) / static_cast<double>(total) : 0.0;
}

std::optional<double> Receiver::latency_s() const {
  if (latencies_.empty()) return std::nullopt;
  std::vector<double> v(latencies_.begin(), latencies_.end());
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace pav::haptics

#include "haptics/udp_sink.hpp"

#include "haptics/packet.hpp"

namespace pav::haptics {

UdpCueSink::UdpCueSink(const Endpoint& to, const HapticsParams& params, const std::string& option)
    : sender_(to, option), params_(params) {}

UdpCueSink::~UdpCueSink() {
  if (!ended_) end(last_t_s_, true);  // left by an exception: the device must still be told to stop
}

void UdpCueSink::send(const Cue& cue, double t_s) {
  if (ended_) return;
  Packet p = packetFor(cue, params_, t_s, sequence_++);
  p.send_time_ns = realtimeNs();
  last_t_s_ = t_s;
  sender_.send(encode(p));
}

void UdpCueSink::end(double t_s, bool) {
  if (ended_) return;
  ended_ = true;
  Packet p;
  p.sequence = sequence_++;
  p.law = params_.law;
  p.sim_time_s = t_s;
  p.flags = kFlagValid | kFlagSessionEnd;  // valid zeros: every output to zero
  p.send_time_ns = realtimeNs();
  sender_.send(encode(p));
}

}  // namespace pav::haptics

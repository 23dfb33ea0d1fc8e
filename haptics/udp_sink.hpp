// The UDP stream as a cue sink: one packet (haptics/packet.hpp) per control tick, the session-end packet when
// the session ends.
#pragma once

#include <cstdint>

#include "haptics/sink.hpp"
#include "haptics/udp.hpp"

namespace pav::haptics {

class UdpCueSink final : public CueSink {
 public:
  /// Resolves and opens the endpoint now (std::invalid_argument naming option and value on failure).
  UdpCueSink(const Endpoint& to, const HapticsParams& params, const std::string& option = "--haptics-udp");
  ~UdpCueSink() override;
  void send(const Cue& cue, double t_s) override;
  void end(double t_s, bool aborted) override;
  const UdpSender& sender() const { return sender_; }
  std::uint32_t next_sequence() const { return sequence_; }

 private:
  UdpSender sender_;
  HapticsParams params_;
  std::uint32_t sequence_ = 0;
  double last_t_s_ = 0.0;
  bool ended_ = false;
};

}  // namespace pav::haptics

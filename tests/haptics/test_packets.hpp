// The packets the haptics tests send: valid, active, the force law, at a sequence number and a time.
#pragma once

#include <cstdint>

#include "haptics/packet.hpp"

namespace pav::test {

inline haptics::Packet forcePacket(std::uint32_t seq, double t) {
  haptics::Packet p;
  p.flags = haptics::kFlagValid | haptics::kFlagActive;
  p.sequence = seq;
  p.law = haptics::Law::kForce;
  p.sim_time_s = t;
  return p;
}

}  // namespace pav::test

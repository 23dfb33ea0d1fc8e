// The haptic UDP stream's packet, format version 1 (specified in haptics/README.md): 72 bytes, little-endian,
// CRC-32 (IEEE 802.3, as zlib.crc32) over the 68 bytes before it. No NaN or infinity is ever encoded: a
// non-finite value is sent as 0 with the valid flag cleared.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "haptics/law.hpp"

namespace pav::haptics {

inline constexpr std::uint32_t kPacketMagic = 0x48564150;  // the bytes "PAVH"
inline constexpr std::uint16_t kPacketVersion = 1;
inline constexpr std::size_t kPacketSize = 72;

/// Packet flags (bits of the flags field).
enum PacketFlag : std::uint16_t {
  kFlagValid = 1u << 0,       // the values are usable (clear: hold nothing, output zero)
  kFlagSaturated = 1u << 1,   // a cue target was clipped at the saturation
  kFlagActive = 1u << 2,      // the cue is non-zero
  kFlagSessionEnd = 1u << 3,  // the session ended (completed or aborted): output zero, the stream stops
};
/// The flags version 1 defines; a packet with any other bit set (or a non-zero reserved byte) is refused.
inline constexpr std::uint16_t kKnownFlags = kFlagValid | kFlagSaturated | kFlagActive | kFlagSessionEnd;

/// One packet's content.
struct Packet {
  std::uint16_t flags = 0;
  std::uint32_t sequence = 0;  // +1 per packet from 0
  Law law = Law::kOff;
  double sim_time_s = 0.0;           // the session's simulated time of the tick
  std::uint64_t send_time_ns = 0;    // sender's CLOCK_REALTIME at sending (latency estimates), 0 unknown
  std::array<float, 3> force_n{};    // device frame = body FLU: x forward, y left, z up
  std::array<float, 3> torque_nm{};  // about x (+: stick to the right), y (+: forward), z (unused, 0)
  float stiffness_npm = 0.0f;
  float damping_nspm = 0.0f;
  float vibration = 0.0f;  // [0, 1]
};

/// CRC-32 (reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF): "123456789" gives
/// 0xCBF43926.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

/// The packet's 72 bytes. Non-finite values become 0 and clear kFlagValid.
std::array<std::uint8_t, kPacketSize> encode(const Packet& packet);

/// Why decode() refused a datagram.
enum class DecodeError { kNone, kSize, kMagic, kVersion, kChecksum, kNonFinite, kReserved };
const char* decodeErrorName(DecodeError error);

/// The packet in bytes, or the reason it is not one of ours.
std::optional<Packet> decode(std::span<const std::uint8_t> bytes, DecodeError* error = nullptr);

/// The packet of one tick's cue: the cue scaled by the device's ranges (HapticsParams::device_*).
Packet packetFor(const Cue& cue, const HapticsParams& params, double sim_time_s, std::uint32_t sequence);

}  // namespace pav::haptics

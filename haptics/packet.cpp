#include "haptics/packet.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "core/names.hpp"

namespace pav::haptics {
namespace {

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559);

// Little-endian stores and loads, whatever the host's byte order.
void put(std::uint8_t* at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) at[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get(const std::uint8_t* at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(at[i]) << (8 * i);
  return v;
}

struct Crc32Table {
  std::array<std::uint32_t, 256> t{};
  constexpr Crc32Table() {
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
  }
};
constexpr Crc32Table kCrcTable;

// Offsets of the fields (README's table).
enum Offset : std::size_t {
  kMagic = 0,
  kVersion = 4,
  kFlags = 6,
  kSequence = 8,
  kLaw = 12,
  kReservedByte = 13,
  kLength = 14,
  kSimTime = 16,
  kSendTime = 24,
  kForce = 32,
  kTorque = 44,
  kStiffness = 56,
  kDamping = 60,
  kVibration = 64,
  kCrc = 68,
};

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const std::uint8_t b : bytes) c = kCrcTable.t[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::array<std::uint8_t, kPacketSize> encode(const Packet& p) {
  std::array<std::uint8_t, kPacketSize> out{};
  std::uint16_t flags = p.flags;
  const auto f32 = [&](std::size_t at, float v) {
    if (!std::isfinite(v)) {
      v = 0.0f;
      flags = static_cast<std::uint16_t>(flags & ~kFlagValid);
    }
    put(&out[at], std::bit_cast<std::uint32_t>(v), 4);
  };
  double t = p.sim_time_s;
  if (!std::isfinite(t)) {
    t = 0.0;
    flags = static_cast<std::uint16_t>(flags & ~kFlagValid);
  }
  put(&out[kMagic], kPacketMagic, 4);
  put(&out[kVersion], kPacketVersion, 2);
  put(&out[kSequence], p.sequence, 4);
  out[kLaw] = static_cast<std::uint8_t>(p.law);
  out[kReservedByte] = 0;
  put(&out[kLength], kPacketSize, 2);
  put(&out[kSimTime], std::bit_cast<std::uint64_t>(t), 8);
  put(&out[kSendTime], p.send_time_ns, 8);
  for (std::size_t i = 0; i < 3; ++i) f32(kForce + 4 * i, p.force_n[i]);
  for (std::size_t i = 0; i < 3; ++i) f32(kTorque + 4 * i, p.torque_nm[i]);
  f32(kStiffness, p.stiffness_npm);
  f32(kDamping, p.damping_nspm);
  f32(kVibration, p.vibration);
  put(&out[kFlags], flags, 2);  // last of the fields: a non-finite value above has cleared kFlagValid
  put(&out[kCrc], crc32(std::span(out.data(), kCrc)), 4);
  return out;
}

const char* decodeErrorName(DecodeError e) {
  constexpr core::EnumName<DecodeError> kNames[] = {{DecodeError::kNone, "none"},
                                                    {DecodeError::kSize, "size"},
                                                    {DecodeError::kMagic, "magic"},
                                                    {DecodeError::kVersion, "version"},
                                                    {DecodeError::kChecksum, "checksum"},
                                                    {DecodeError::kNonFinite, "non-finite value"},
                                                    {DecodeError::kReserved, "reserved bits set"}};
  return core::nameOf(kNames, e);
}

std::optional<Packet> decode(std::span<const std::uint8_t> b, DecodeError* error) {
  const auto fail = [&](DecodeError e) {
    if (error) *error = e;
    return std::optional<Packet>();
  };
  if (error) *error = DecodeError::kNone;
  if (b.size() != kPacketSize) return fail(DecodeError::kSize);
  if (get(&b[kMagic], 4) != kPacketMagic) return fail(DecodeError::kMagic);
  if (get(&b[kVersion], 2) != kPacketVersion || get(&b[kLength], 2) != kPacketSize)
    return fail(DecodeError::kVersion);
  if (get(&b[kCrc], 4) != crc32(b.first(kCrc))) return fail(DecodeError::kChecksum);
  Packet p;
  p.flags = static_cast<std::uint16_t>(get(&b[kFlags], 2));
  // Bits and bytes version 1 reserves are 0: a packet that sets them is from a sender this receiver does not
  // understand (or forged), not one to drive a device with.
  if ((p.flags & ~kKnownFlags) != 0 || b[kReservedByte] != 0) return fail(DecodeError::kReserved);
  p.sequence = static_cast<std::uint32_t>(get(&b[kSequence], 4));
  p.law = static_cast<Law>(b[kLaw] <= static_cast<std::uint8_t>(Law::kFilter) ? b[kLaw] : 0);
  p.sim_time_s = std::bit_cast<double>(get(&b[kSimTime], 8));
  p.send_time_ns = get(&b[kSendTime], 8);
  const auto f32 = [&](std::size_t at) {
    return std::bit_cast<float>(static_cast<std::uint32_t>(get(&b[at], 4)));
  };
  for (std::size_t i = 0; i < 3; ++i) p.force_n[i] = f32(kForce + 4 * i);
  for (std::size_t i = 0; i < 3; ++i) p.torque_nm[i] = f32(kTorque + 4 * i);
  p.stiffness_npm = f32(kStiffness);
  p.damping_nspm = f32(kDamping);
  p.vibration = f32(kVibration);
  bool finite = std::isfinite(p.sim_time_s) && std::isfinite(p.stiffness_npm) &&
                std::isfinite(p.damping_nspm) && std::isfinite(p.vibration);
  for (std::size_t i = 0; i < 3; ++i)
    finite = finite && std::isfinite(p.force_n[i]) && std::isfinite(p.torque_nm[i]);
  if (!finite) return fail(DecodeError::kNonFinite);  // a correct sender never sends one (checksum passed)
  return p;
}

Packet packetFor(const Cue& cue, const HapticsParams& prm, double sim_time_s, std::uint32_t sequence) {
  Packet p;
  p.sequence = sequence;
  p.law = cue.law;
  p.sim_time_s = sim_time_s;
  p.flags = kFlagValid;
  if (cue.saturated) p.flags |= kFlagSaturated;
  if (cue.active) p.flags |= kFlagActive;
  const auto f = [](double v) { return static_cast<float>(v); };
  // Stick axes [roll, pitch, throttle] back into the body frame: x forward = pitch, y left = -roll, z up.
  p.force_n = {f(cue.axes[1] * prm.device_force_n), f(-cue.axes[0] * prm.device_force_n),
               f(cue.axes[2] * prm.device_force_n)};
  p.torque_nm = {f(cue.axes[0] * prm.device_torque_nm), f(cue.axes[1] * prm.device_torque_nm), 0.0f};
  double k = 0.0;
  for (const double s : cue.stiffness) k = std::max(k, std::abs(s));
  p.stiffness_npm = f(k * prm.device_stiffness_npm);
  p.damping_nspm = cue.active ? f(prm.device_damping_nspm) : 0.0f;
  p.vibration = f(cue.vibration);
  return p;
}

}  // namespace pav::haptics

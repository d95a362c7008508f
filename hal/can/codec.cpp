#include "hal/can/codec.hpp"

#include <cmath>

#include "hal/can/crc8.hpp"
#include "hal/can/frame_profile.hpp"

namespace midaas::hal::can {
namespace {

namespace p = profile;

// The 8 data bytes as one little-endian word: frame bit n is word bit n (Intel layout).
std::uint64_t to_word(const std::array<std::uint8_t, 8>& d) {
  std::uint64_t w = 0;
  for (unsigned i = 0; i < 8; ++i)
    w |= static_cast<std::uint64_t>(d[i]) << (8 * i);
  return w;
}

std::array<std::uint8_t, 8> to_bytes(std::uint64_t w) {
  std::array<std::uint8_t, 8> d{};
  for (unsigned i = 0; i < 8; ++i)
    d[i] = static_cast<std::uint8_t>(w >> (8 * i));
  return d;
}

void put(std::uint64_t& w, unsigned bit, unsigned bits, std::uint64_t raw) {
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  w = (w & ~(mask << bit)) | ((raw & mask) << bit);
}

std::uint64_t get(std::uint64_t w, unsigned bit, unsigned bits) {
  return (w >> bit) & ((std::uint64_t{1} << bits) - 1);
}

std::int64_t get_signed(std::uint64_t w, unsigned bit, unsigned bits) {
  const std::uint64_t raw = get(w, bit, bits);
  const std::uint64_t sign = std::uint64_t{1} << (bits - 1);
  return static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);
}

// value / scale rounded to the nearest step and saturated to [lo, hi]; NaN -> 0.
std::int64_t to_raw(double value, double scale, std::int64_t lo, std::int64_t hi) {
  if (std::isnan(value))
    return 0;
  const double steps = value / scale;
  if (steps <= static_cast<double>(lo))
    return lo;
  if (steps >= static_cast<double>(hi))
    return hi;
  return std::llround(steps);
}

std::int64_t signed_max(unsigned bits) {
  return (std::int64_t{1} << (bits - 1)) - 1;
}

std::uint8_t crc_of(std::uint32_t id, const std::array<std::uint8_t, 8>& d) {
  const std::uint8_t data_id[2] = {static_cast<std::uint8_t>(id & 0xFF),
                                   static_cast<std::uint8_t>((id >> 8) & 0xFF)};
  std::uint8_t crc = crc8h2f_update(kCrc8H2FInit, data_id);
  crc = crc8h2f_update(crc, std::span<const std::uint8_t>(d.data(), 7));
  return crc8h2f_final(crc);
}

CanFrame seal(std::uint32_t id, std::uint64_t w, std::uint8_t counter) {
  put(w, p::kCounterBit, p::kCounterBits, counter);
  CanFrame f;
  f.id = id;
  f.dlc = p::kDlc;
  f.data = to_bytes(w);
  f.data[7] = crc_of(id, f.data);
  return f;
}

// Identifier, DLC and CRC checks shared by every decoder.
DecodeError check(const CanFrame& f, bool id_ok) {
  if (!id_ok || f.error || f.extended || f.remote)
    return DecodeError::kUnknownId;
  if (f.dlc != p::kDlc)
    return DecodeError::kDlc;
  if (crc_of(f.id, f.data) != f.data[7])
    return DecodeError::kCrc;
  return DecodeError::kNone;
}

std::uint8_t counter_of(std::uint64_t w) {
  return static_cast<std::uint8_t>(get(w, p::kCounterBit, p::kCounterBits));
}

bool in_range(std::uint32_t id, std::uint32_t base) {
  return id > base && id <= base + static_cast<std::uint32_t>(kSurfaces);
}

}  // namespace

std::uint8_t frame_crc(const CanFrame& f) {
  return crc_of(f.id, f.data);
}

FrameKind classify(const CanFrame& f) {
  if (f.error)
    return FrameKind::kError;
  if (f.extended || f.remote)
    return FrameKind::kUnknown;
  if (f.id == p::kCommandId)
    return FrameKind::kCommand;
  if (in_range(f.id, p::kFeedbackIdBase))
    return FrameKind::kFeedback;
  if (in_range(f.id, p::kHeartbeatIdBase) || f.id == p::kHeartbeatIdBase + p::kFlightComputerNode) {
    return FrameKind::kHeartbeat;
  }
  return FrameKind::kUnknown;
}

bool surface_of_node(std::uint32_t node, Surface& out) {
  if (node < 1 || node > kSurfaces)
    return false;
  out = surface_at(node - 1);
  return true;
}

double quantize_command_position(double rad) {
  const std::int64_t m = signed_max(p::kCmdSurfaceBits);
  return static_cast<double>(to_raw(rad, p::kCmdPositionScale, -m - 1, m)) * p::kCmdPositionScale;
}

double quantize_throttle(double throttle) {
  return static_cast<double>(to_raw(throttle, p::kCmdThrottleScale, 0, 1000)) *
         p::kCmdThrottleScale;
}

CanFrame encode_command(const CommandPayload& c) {
  std::uint64_t w = 0;
  const std::int64_t m = signed_max(p::kCmdSurfaceBits);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const std::int64_t raw = to_raw(c.position_rad[i], p::kCmdPositionScale, -m - 1, m);
    put(w, p::kCmdSurfaceBit[i], p::kCmdSurfaceBits, static_cast<std::uint64_t>(raw));
  }
  // Throttle saturates at 1.0 (raw 1000) although the field could carry 1.023.
  put(w, p::kCmdThrottleBit, p::kCmdThrottleBits,
      static_cast<std::uint64_t>(to_raw(c.throttle, p::kCmdThrottleScale, 0, 1000)));
  return seal(p::kCommandId, w, c.counter);
}

CanFrame encode_feedback(const FeedbackPayload& fb) {
  std::uint64_t w = 0;
  const std::int64_t m = signed_max(16);
  put(w, p::kFbPositionBit, 16,
      static_cast<std::uint64_t>(to_raw(fb.position_rad, p::kFbPositionScale, -m - 1, m)));
  put(w, p::kFbRateBit, 16,
      static_cast<std::uint64_t>(to_raw(fb.rate_rad_s, p::kFbRateScale, -m - 1, m)));
  put(w, p::kFbStatusBit, 8, fb.status);
  put(w, p::kFbEchoBit, 4, fb.command_echo);
  put(w, p::kFbMissedBit, 4, fb.commands_missed);
  return seal(p::feedback_id(fb.surface), w, fb.counter);
}

CanFrame encode_heartbeat(const HeartbeatPayload& hb) {
  std::uint64_t w = 0;
  put(w, p::kHbStateBit, 8, static_cast<std::uint8_t>(hb.state));
  put(w, p::kHbNodeBit, 8, hb.node);
  return seal(p::kHeartbeatIdBase + hb.node, w, hb.counter);
}

DecodeError decode_command(const CanFrame& f, CommandPayload& out) {
  const DecodeError e = check(f, f.id == p::kCommandId);
  if (e != DecodeError::kNone)
    return e;
  const std::uint64_t w = to_word(f.data);
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    out.position_rad[i] =
        static_cast<double>(get_signed(w, p::kCmdSurfaceBit[i], p::kCmdSurfaceBits)) *
        p::kCmdPositionScale;
  }
  const double throttle =
      static_cast<double>(get(w, p::kCmdThrottleBit, p::kCmdThrottleBits)) * p::kCmdThrottleScale;
  out.throttle = throttle > 1.0 ? 1.0 : throttle;
  out.counter = counter_of(w);
  return DecodeError::kNone;
}

DecodeError decode_feedback(const CanFrame& f, FeedbackPayload& out) {
  const DecodeError e = check(f, !f.extended && in_range(f.id, p::kFeedbackIdBase));
  if (e != DecodeError::kNone)
    return e;
  const std::uint64_t w = to_word(f.data);
  surface_of_node(f.id - p::kFeedbackIdBase, out.surface);
  out.position_rad =
      static_cast<double>(get_signed(w, p::kFbPositionBit, 16)) * p::kFbPositionScale;
  out.rate_rad_s = static_cast<double>(get_signed(w, p::kFbRateBit, 16)) * p::kFbRateScale;
  out.status = static_cast<std::uint8_t>(get(w, p::kFbStatusBit, 8));
  out.command_echo = static_cast<std::uint8_t>(get(w, p::kFbEchoBit, 4));
  out.commands_missed = static_cast<std::uint8_t>(get(w, p::kFbMissedBit, 4));
  out.counter = counter_of(w);
  return DecodeError::kNone;
}

DecodeError decode_heartbeat(const CanFrame& f, HeartbeatPayload& out) {
  const bool id_ok = classify(f) == FrameKind::kHeartbeat;
  const DecodeError e = check(f, id_ok);
  if (e != DecodeError::kNone)
    return e;
  const std::uint64_t w = to_word(f.data);
  const auto node = static_cast<std::uint8_t>(get(w, p::kHbNodeBit, 8));
  // The node number inside must match the identifier (a second, independent check).
  if (node != f.id - p::kHeartbeatIdBase)
    return DecodeError::kUnknownId;
  const auto state = static_cast<std::uint8_t>(get(w, p::kHbStateBit, 8));
  if (state > static_cast<std::uint8_t>(NodeState::kFault))
    return DecodeError::kUnknownId;
  out.node = node;
  out.state = static_cast<NodeState>(state);
  out.counter = counter_of(w);
  return DecodeError::kNone;
}

}  // namespace midaas::hal::can

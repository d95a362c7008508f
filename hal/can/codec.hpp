#pragma once
// The one codec both the flight computer and the simulator use: pure functions, no allocation.

#include <array>
#include <cstdint>

#include "hal/api/actuator_feedback.hpp"
#include "hal/api/hal_limits.hpp"
#include "hal/can/can_frame.hpp"

namespace midaas::hal::can {

enum class FrameKind : std::uint8_t { kCommand, kFeedback, kHeartbeat, kError, kUnknown };

enum class DecodeError : std::uint8_t {
  kNone = 0,
  kUnknownId,  // identifier not in the profile, extended or remote frame
  kDlc,        // data length is not profile::kDlc
  kCrc,        // CRC mismatch
};

struct CommandPayload {
  std::array<double, kSurfaces> position_rad{};
  double throttle = 0.0;
  std::uint8_t counter = 0;  // 0..15
};

struct FeedbackPayload {
  Surface surface = Surface::kStabilator;
  double position_rad = 0.0;
  double rate_rad_s = 0.0;
  std::uint8_t status = 0;
  std::uint8_t command_echo = 0;     // 0..15
  std::uint8_t commands_missed = 0;  // 0..15: command frames missed so far, modulo 16
  std::uint8_t counter = 0;          // 0..15
};

struct HeartbeatPayload {
  std::uint8_t node = 0;  // 1..3 actuator nodes, profile::kFlightComputerNode
  NodeState state = NodeState::kBoot;
  std::uint8_t counter = 0;
};

// Classifies by identifier only (no payload checks); error frames first.
FrameKind classify(const CanFrame& frame);

// Node number -> surface for feedback/heartbeat identifiers; false if not an actuator node.
bool surface_of_node(std::uint32_t node, Surface& out);

// Values outside a signal's range saturate at its limits; a NaN encodes as 0 (neutral).
CanFrame encode_command(const CommandPayload& payload);
CanFrame encode_feedback(const FeedbackPayload& payload);
CanFrame encode_heartbeat(const HeartbeatPayload& payload);

// Check identifier, DLC, CRC (in that order) and unpack. `out` is untouched unless kNone.
DecodeError decode_command(const CanFrame& frame, CommandPayload& out);
DecodeError decode_feedback(const CanFrame& frame, FeedbackPayload& out);
DecodeError decode_heartbeat(const CanFrame& frame, HeartbeatPayload& out);

// The CRC byte a profile frame with this identifier and bytes 0..6 must carry (tests and fault
// injection craft frames with it).
std::uint8_t frame_crc(const CanFrame& frame);

// Quantisation the wire applies (what a round trip returns for an in-range value).
double quantize_command_position(double rad);
double quantize_throttle(double throttle);

}  // namespace midaas::hal::can

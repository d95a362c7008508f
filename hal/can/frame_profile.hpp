#pragma once
// The MIDAAS actuator frame profile: identifiers, bit layout, scaling. hal/can/midaas.dbc says
// the same thing for tools; tests/hal/dbc_test.cpp checks the two agree. See README.md.

#include <cstdint>

#include "hal/api/hal_limits.hpp"

namespace midaas::hal::can::profile {

// Identifiers (11-bit). Lower id = higher arbitration priority: commands beat feedback beats
// heartbeats.
inline constexpr std::uint32_t kCommandId = 0x100;
inline constexpr std::uint32_t kFeedbackIdBase = 0x180;   // + node (1..3)
inline constexpr std::uint32_t kHeartbeatIdBase = 0x700;  // + node (1..3); 0x710 flight computer
inline constexpr std::uint32_t kFlightComputerNode = 0x10;
inline constexpr std::uint8_t kDlc = 8;  // every profile frame is a full classic frame

// Node number of the actuator ECU that drives a surface.
inline constexpr std::uint32_t node_of(Surface s) {
  return static_cast<std::uint32_t>(s) + 1;
}
inline constexpr std::uint32_t feedback_id(Surface s) {
  return kFeedbackIdBase + node_of(s);
}
inline constexpr std::uint32_t heartbeat_id(Surface s) {
  return kHeartbeatIdBase + node_of(s);
}

// Every frame: alive counter in bits 52..55 (4 bits, +1 mod 16 per frame of that id) and an
// AUTOSAR CRC8H2F in byte 7 over [id low byte, id high byte, bytes 0..6] (E2E profile 2 style:
// the data id makes a frame copied to the wrong identifier fail its CRC). Signals are Intel
// (little-endian) bit fields; bit n of the frame is bit (n % 8) of byte (n / 8).
inline constexpr unsigned kCounterBit = 52;
inline constexpr unsigned kCounterBits = 4;
inline constexpr unsigned kCrcBit = 56;

// Command frame 0x100: three surfaces 14-bit signed + throttle 10-bit unsigned.
inline constexpr unsigned kCmdSurfaceBits = 14;
inline constexpr unsigned kCmdSurfaceBit[kSurfaces] = {0, 14, 28};  // stab, aileron, rudder
inline constexpr double kCmdPositionScale = 1e-4;                   // rad per bit, +-0.8191 rad
inline constexpr unsigned kCmdThrottleBit = 42;
inline constexpr unsigned kCmdThrottleBits = 10;
inline constexpr double kCmdThrottleScale = 1e-3;  // per bit, 0..1.023 (clamped to 1.0)

// Feedback frame 0x181..0x183: measured position, rate, status, command echo.
inline constexpr unsigned kFbPositionBit = 0;     // 16-bit signed
inline constexpr double kFbPositionScale = 1e-4;  // rad per bit, +-3.2767 rad
inline constexpr unsigned kFbRateBit = 16;        // 16-bit signed
inline constexpr double kFbRateScale = 1e-3;      // rad/s per bit, +-32.767 rad/s
inline constexpr unsigned kFbStatusBit = 32;      // 8 bits, hal::actuator_status
inline constexpr unsigned kFbEchoBit = 40;        // 4 bits: alive counter of the applied command
// 4 bits: command frames the node found missing (alive-counter gaps) since it started, modulo 16:
// the flight computer counts the change, so a lost feedback frame loses no count.
inline constexpr unsigned kFbMissedBit = 44;

// Heartbeat frame 0x701..0x703, 0x710: node state, node number.
inline constexpr unsigned kHbStateBit = 0;  // 8 bits, hal::NodeState
inline constexpr unsigned kHbNodeBit = 8;   // 8 bits

}  // namespace midaas::hal::can::profile

#pragma once
// What the actuator nodes report back, and how the flight computer sees each node.

#include <array>
#include <cstdint>
#include <type_traits>

#include "hal/api/hal_limits.hpp"

namespace midaas::hal {

// Status bits an actuator node sets in its feedback frame (the .dbc names them the same way).
namespace actuator_status {
inline constexpr std::uint8_t kEngaged = 1u << 0;          // servo loop closed on the command
inline constexpr std::uint8_t kPositionLimited = 1u << 1;  // command clipped at the travel stop
inline constexpr std::uint8_t kRateLimited = 1u << 2;      // surface moving at its rate limit
inline constexpr std::uint8_t kFault = 1u << 3;            // node-detected fault (motor, sensor)
inline constexpr std::uint8_t kCommandTimeout = 1u << 4;   // node saw no valid command lately
}  // namespace actuator_status

// Heartbeat state of a node (CANopen-like).
enum class NodeState : std::uint8_t { kBoot = 0, kOperational = 1, kFault = 2 };

// Plant side: what one actuator node measures and sends each step.
struct SurfaceReport {
  double position_rad = 0.0;
  double rate_rad_s = 0.0;
  std::uint8_t status = 0;   // actuator_status bits
  std::int64_t time_ns = 0;  // node's measurement time (used as the frame timestamp in loopback)
};

// Flight-computer side: the newest accepted feedback of one node and its liveness.
struct SurfaceFeedback {
  double position_rad = 0.0;
  double rate_rad_s = 0.0;
  std::uint8_t status = 0;             // actuator_status bits from the node
  std::uint8_t command_echo = 0;       // alive counter of the last command the node applied
  std::uint64_t commands_missed = 0;   // command frames the node reported missing, so far
  std::int64_t receive_time_ns = 0;    // kernel receive timestamp on CLOCK_MONOTONIC (0: never)
  std::int64_t heartbeat_time_ns = 0;  // newest valid heartbeat (0: never)
  NodeState node_state = NodeState::kBoot;  // from the newest heartbeat
  std::uint64_t frames = 0;                 // accepted feedback frames
  bool alive = false;  // feedback or heartbeat within the node timeout at poll()
};

struct ActuatorFeedback {
  std::array<SurfaceFeedback, kSurfaces> surfaces{};  // indexed by index(Surface)
};

static_assert(std::is_trivially_copyable_v<ActuatorFeedback>);

}  // namespace midaas::hal

#pragma once
// Compile-time capacities of the inner loop. Everything the loop touches is sized by these, so
// no container grows after start(). The counts actually used come from the config file.

#include <cstddef>

namespace midaas::fcs {

// Sensor channels a sample can carry (the HAL's SensorSample capacity; checked in loop/).
inline constexpr std::size_t kMaxSensors = 128;
// Directions of the sensors' low-band response the consistency check can hold
// (health/sensor_consistency_monitor.hpp): 32 x kMaxSensors doubles, 32 KB.
inline constexpr std::size_t kMaxConsistencyRank = 32;
// Loop steps an actuator's feedback frame may trail its command beyond the one the loop expects
// (health.frozen_feedback_lag_s; health/frozen_surface_monitor.hpp keeps this many past states).
inline constexpr std::size_t kMaxFeedbackLagSteps = 8;
// Control surfaces driven by actuator ECUs, in model input order.
inline constexpr std::size_t kSurfaces = 3;
// Model inputs the loop commands: the surfaces, then the throttle. G rows follow this order.
inline constexpr std::size_t kInputs = kSurfaces + 1;

enum Input : std::size_t { kStabilator = 0, kAileron = 1, kRudder = 2, kThrottle = 3 };

inline constexpr const char* kInputNames[kInputs] = {"stabilator_cmd", "aileron_cmd", "rudder_cmd",
                                                     "throttle_cmd"};

}  // namespace midaas::fcs

#pragma once
// Why a sensor channel or a surface is out of use; bits so several reasons can stack. These are
// what the telemetry reports per channel and per surface.

#include <cstdint>

namespace midaas::fcs {

namespace sensor_flag {
inline constexpr std::uint8_t kStale = 1u << 0;          // sample older than sensor_stale_s
inline constexpr std::uint8_t kNotFinite = 1u << 1;      // NaN or inf
inline constexpr std::uint8_t kOutOfRange = 1u << 2;     // |y| > sensor_abs_limit
inline constexpr std::uint8_t kSourceInvalid = 1u << 3;  // the sensor unit's validity bit clear
inline constexpr std::uint8_t kStuck = 1u << 4;          // value repeated for sensor_stuck_s
// Disagrees with the other channels (a bias): reported, the channel stays in the control laws.
inline constexpr std::uint8_t kInconsistent = 1u << 5;
}  // namespace sensor_flag

namespace surface_flag {
inline constexpr std::uint8_t kFrozen = 1u << 0;           // measured does not follow commanded
inline constexpr std::uint8_t kFeedbackTimeout = 1u << 1;  // ECU stopped answering
inline constexpr std::uint8_t kEcuFault = 1u << 2;         // ECU reported a fault in its status
inline constexpr std::uint8_t kBusOff = 1u << 3;           // transport reports the bus unusable
}  // namespace surface_flag

}  // namespace midaas::fcs

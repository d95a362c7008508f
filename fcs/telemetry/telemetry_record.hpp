#pragma once
// One loop step as the loop saw it: what it read, what it decided, why, and how long it took.
// Fixed size and trivially copyable: the loop copies it into the SPSC ring; a writer thread (or
// the adaptation thread) drains the ring. No I/O and no formatting happen in the loop.

#include <array>
#include <cstdint>
#include <type_traits>

#include "fcs/config/dimensions.hpp"
#include "platform/sync/spsc_ring.hpp"

namespace midaas::fcs {

struct TelemetryRecord {
  std::uint64_t step = 0;            // timer grid index k
  std::int64_t deadline_ns = 0;      // t0 + k * period
  std::int64_t lateness_ns = 0;      // wake - deadline
  std::int64_t compute_ns = 0;       // wake -> command sent
  std::uint64_t missed_periods = 0;  // periods skipped right before this step
  std::uint64_t sensor_sequence = 0;
  std::int64_t sensor_age_ns = 0;
  std::uint16_t sensor_count = 0;
  std::uint16_t sensors_flagged = 0;
  std::uint8_t gain_mode = 0;     // GainMode
  std::uint8_t bus_state = 0;     // hal::BusState
  std::uint8_t send_result = 0;   // hal::SendResult of this step's command
  std::uint64_t bus_dropped = 0;  // frames the actuator bus refused so far (CRC, DLC, counter, id)
  // Command frames an actuator node reported missing so far (the most any node reported).
  std::uint64_t commands_missed = 0;
  std::uint64_t gain_version = 0;
  std::uint32_t gains_rejected = 0;  // gain sets refused so far (invalid, mis-shaped, not finite)
  double gain_fade = 0.0;
  std::array<double, 3> stick{};  // roll, pitch, yaw
  std::array<double, kInputs> shaped_pilot{};
  std::array<double, kInputs> sas{};
  std::array<double, kInputs> midaas{};
  std::array<double, kInputs> excitation{};  // identification excitation summed in (0: off)
  std::array<double, kInputs> command{};     // after limits: what was sent
  std::array<double, kSurfaces> measured_position{};
  std::array<double, kSurfaces> measured_rate{};
  std::array<std::uint8_t, kSurfaces> surface_flags{};
  std::array<double, kMaxSensors> y{};  // raw sensor values as received
  std::array<std::uint8_t, kMaxSensors> sensor_flags{};
};

static_assert(std::is_trivially_copyable_v<TelemetryRecord>);

// 4096 records: 16 s at 250 Hz, 4 s at 1 kHz between drains before records are dropped (and
// counted as dropped by the ring).
inline constexpr std::size_t kTelemetryCapacity = 4096;
using TelemetryRing = platform::SpscRing<TelemetryRecord, kTelemetryCapacity>;

}  // namespace midaas::fcs

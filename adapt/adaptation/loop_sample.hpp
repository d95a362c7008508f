#pragma once
// What the adaptation thread learns of one loop step, in its own terms (adapt never knows fcs):
// the composition root turns each telemetry record into one of these. Views only: the feeder
// copies them into the window before the record goes away.

#include <cstdint>
#include <span>

namespace midaas::adaptation {

struct LoopSample {
  std::int64_t time_ns = 0;
  std::span<const double> excitation;  // per surface: the identification excitation summed in
  std::span<const double> command;     // per surface: the command sent (after limits)
  std::span<const double> y;           // per sensor: the value the loop received
  std::span<const std::uint8_t> sensor_flags;  // per sensor: 0 valid, else why not
  std::uint32_t surface_flags = 0;             // bit i: surface i flagged (frozen, silent, ...)
};

}  // namespace midaas::adaptation

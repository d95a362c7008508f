#pragma once
// The campaign's fault list: a seeded random schedule over a flight, one fault per slot so that
// every detection can be told apart, each with its kind, target and size. The same seed gives the
// same schedule on every machine (plant::Random: mt19937_64 and our own transforms).

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace midaas::campaign {

enum class FaultKind : std::uint8_t {
  kFeedbackLoss,     // CAN: an ECU's feedback frames lost for a while
  kFeedbackCorrupt,  // CAN: one bit of a few feedback frames flipped on the wire
  kFeedbackDelay,    // CAN: an ECU's feedback held back, then delivered late in a burst
  kCommandCorrupt,   // CAN: one bit of a command frame flipped before the ECU reads it
  kCommandLoss,      // CAN: a command frame lost before the ECU
  kBusOff,           // CAN: the controllers report bus-off (error frame)
  kSampleDrop,       // DDS: sensor samples lost
  kSensorNan,        // sensor unit: one channel reads NaN for a while
  kSensorStuck,      // sensor unit: one channel holds its value
  kSensorBias,       // sensor unit: one channel reads with an offset
  kSurfaceFrozen,    // actuator: a surface stops moving (once per surface)
  kGainRefused,      // adaptation: a set its envelope refused arrives marked not valid
  kGainNotFinite,    // adaptation: a set with a NaN gain arrives marked valid
  kGainMisShaped,    // adaptation: a set sized for another sensor count
};
inline constexpr std::size_t kFaultKinds = 14;

std::string_view fault_name(FaultKind kind);

struct Fault {
  FaultKind kind = FaultKind::kFeedbackLoss;
  std::int64_t step = 0;      // loop step the fault starts at
  std::size_t target = 0;     // surface or sensor channel
  std::uint32_t frames = 1;   // frames or samples it takes
  std::int64_t duration = 0;  // steps it lasts (sensor faults, freeze), or the delay in steps
  std::uint8_t byte = 0;      // bit flips: where
  std::uint8_t bit = 0;
  double sign = 1.0;  // bias: which way
};

struct ScheduleOptions {
  std::uint64_t seed = 1;
  std::int64_t steps = 0;         // flight length
  std::int64_t first_step = 500;  // calm flight before the first fault
  std::int64_t slot_steps = 375;  // one fault per slot (1.5 s at 250 Hz)
  std::size_t surfaces = 3;
  std::size_t channels = 81;
};

// Faults in step order; each kind in turn is drawn at random, a frozen surface at most once per
// surface (the monitor latches).
std::vector<Fault> make_schedule(const ScheduleOptions& options);

}  // namespace midaas::campaign

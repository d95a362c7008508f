#include "tests/fault_campaign/fault_schedule.hpp"

#include <array>

#include "plant_sim/sim/random.hpp"

namespace midaas::campaign {
namespace {

// Uniform integer in [lo, hi].
std::int64_t between(plant::Random& rng, std::int64_t lo, std::int64_t hi) {
  return lo + static_cast<std::int64_t>(rng.uniform() * static_cast<double>(hi - lo + 1));
}

}  // namespace

std::string_view fault_name(FaultKind kind) {
  constexpr std::array<std::string_view, kFaultKinds> names = {
      "CAN feedback loss", "CAN feedback corrupt", "CAN feedback delay", "CAN command corrupt",
      "CAN command loss",  "CAN bus-off",          "DDS sample drop",    "sensor NaN",
      "sensor stuck",      "sensor bias",          "surface frozen",     "gain set refused",
      "gain set NaN",      "gain set mis-shaped"};
  return names[static_cast<std::size_t>(kind)];
}

std::vector<Fault> make_schedule(const ScheduleOptions& o) {
  plant::Random rng(o.seed);
  std::vector<Fault> faults;
  std::vector<bool> frozen(o.surfaces, false);
  for (std::int64_t slot = o.first_step; slot + o.slot_steps <= o.steps; slot += o.slot_steps) {
    Fault f;
    f.kind = static_cast<FaultKind>(between(rng, 0, kFaultKinds - 1));
    f.step = slot + between(rng, 0, 50);
    f.target = static_cast<std::size_t>(between(rng, 0, static_cast<std::int64_t>(o.surfaces) - 1));
    f.byte = static_cast<std::uint8_t>(between(rng, 0, 7));
    f.bit = static_cast<std::uint8_t>(between(rng, 0, 7));
    f.sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
    switch (f.kind) {
      case FaultKind::kFeedbackLoss:
        f.frames = static_cast<std::uint32_t>(between(rng, 15, 40));  // longer than the timeout
        break;
      case FaultKind::kFeedbackCorrupt:
        f.frames = static_cast<std::uint32_t>(between(rng, 1, 3));
        break;
      case FaultKind::kFeedbackDelay:
        f.duration = between(rng, 15, 30);
        break;
      case FaultKind::kCommandCorrupt:
      case FaultKind::kCommandLoss:
        f.frames = static_cast<std::uint32_t>(between(rng, 1, 2));
        break;
      case FaultKind::kSampleDrop:
        f.frames = static_cast<std::uint32_t>(between(rng, 1, 10));
        break;
      case FaultKind::kSensorNan:
      case FaultKind::kSensorStuck:
      case FaultKind::kSensorBias:
        f.target =
            static_cast<std::size_t>(between(rng, 0, static_cast<std::int64_t>(o.channels) - 1));
        f.duration = between(rng, 50, 150);
        break;
      case FaultKind::kSurfaceFrozen:
        if (frozen[f.target]) {
          f.kind = FaultKind::kFeedbackLoss;  // that surface is latched frozen already
          f.frames = 20;
          break;
        }
        frozen[f.target] = true;
        f.duration = 250;
        break;
      case FaultKind::kBusOff:
      case FaultKind::kGainRefused:
      case FaultKind::kGainNotFinite:
      case FaultKind::kGainMisShaped:
        break;
    }
    faults.push_back(f);
  }
  return faults;
}

}  // namespace midaas::campaign

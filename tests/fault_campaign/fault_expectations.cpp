#include "tests/fault_campaign/fault_expectations.hpp"

#include <cmath>

#include "tests/fault_campaign/fault_schedule.hpp"

namespace midaas::campaign {

std::vector<Expectation> expectations(const fcs::FcsConfig& c) {
  const auto steps = [&](double s) {
    return static_cast<std::int64_t>(std::ceil(s / c.loop.period_s - 1e-9));
  };
  const std::int64_t timeout = steps(c.health.feedback_timeout_s) + 2;
  std::vector<Expectation> e(kFaultKinds);
  const auto set = [&](FaultKind k, Expectation x) { e[static_cast<std::size_t>(k)] = x; };
  set(FaultKind::kFeedbackLoss, {true, timeout, "surface_flags kFeedbackTimeout"});
  set(FaultKind::kFeedbackCorrupt, {true, 1, "bus_dropped (CRC)"});
  set(FaultKind::kFeedbackDelay, {true, timeout, "surface_flags kFeedbackTimeout"});
  set(FaultKind::kCommandCorrupt, {true, 1, "ECU drop_crc (plant side only)"});
  // The node counts the gap at the next command and says so in its next feedback.
  set(FaultKind::kCommandLoss, {true, 3, "commands_missed (the ECU's count in its feedback)"});
  set(FaultKind::kBusOff, {true, 1, "bus_state, surface_flags kBusOff"});
  set(FaultKind::kSampleDrop, {true, 1, "sensor_sequence repeats (kStale past 20 ms)"});
  set(FaultKind::kSensorNan, {true, 2, "sensor_flags kNotFinite"});
  set(FaultKind::kSensorStuck,
      {true, steps(c.health.sensor_stuck_s) + 2, "sensor_flags kStuck (an exact repeat)"});
  // A bias counts once it is twice the smallest the check flags (campaign_flight.cpp): the
  // low-pass has risen far enough by this time.
  set(FaultKind::kSensorBias,
      {true, steps(0.25), "sensor_flags kInconsistent (analytic redundancy in the low band)"});
  set(FaultKind::kSurfaceFrozen,
      {true, steps(0.1), "surface_flags kFrozen (bound from the command's motion)"});
  set(FaultKind::kGainRefused, {true, 1, "gains_rejected, gain_version kept"});
  set(FaultKind::kGainNotFinite, {true, 1, "gains_rejected, gain_version kept"});
  set(FaultKind::kGainMisShaped, {true, 1, "gains_rejected, gain_version kept"});
  return e;
}

}  // namespace midaas::campaign

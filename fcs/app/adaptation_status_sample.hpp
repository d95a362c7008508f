#pragma once
// The adaptation thread's verdicts as the HAL's fixed-size status sample a ground station reads
// (hal/api/adaptation_status.hpp): what does not fit (more modes, targets or stages than the
// sample carries, a longer text) is cut, and the cut is said in the text.

#include <cstdint>

#include "adapt/adaptation/adaptation_ports.hpp"
#include "adapt/adaptation/cycle_report.hpp"
#include "hal/api/adaptation_status.hpp"

namespace midaas::fcs {

hal::AdaptationStatus status_sample(const adaptation::CycleReport& report, std::int64_t time_ns);

// last_cycle: the cycle number of the latest report before the rollback.
hal::AdaptationStatus status_sample(const adaptation::GuardEvent& event, std::uint64_t last_cycle,
                                    std::int64_t time_ns);

}  // namespace midaas::fcs

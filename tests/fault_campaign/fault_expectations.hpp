#pragma once
// What the product must show for each fault kind, where, and how soon: the campaign's bounds,
// from the flight computer's own config (a feedback timeout is the configured timeout plus the
// steps to notice it). A kind the product has no detection for says so (a finding).

#include <cstdint>
#include <string>
#include <vector>

#include "fcs/config/fcs_config.hpp"

namespace midaas::campaign {

// What must show a fault, and how soon.
struct Expectation {
  bool detectable = true;        // false: the product has no detection for it (a finding)
  std::int64_t bound_steps = 1;  // from the step it becomes observable
  std::string evidence;          // the telemetry field (or why nothing shows)
};

// One per FaultKind, in its order.
std::vector<Expectation> expectations(const fcs::FcsConfig& config);

}  // namespace midaas::campaign

#pragma once
// The fault campaign's flight: the real FlightLoop on the stepped clock, the real CAN actuator
// and ECU buses over the in-process frame bus (through a FaultyFrameTransport on the ECU side),
// the plant station and its simulator on the tracking task, as `midaas fly` wires them. Each
// fault of the schedule goes in through the seam that models it (frame transport, error frame on
// the bus, lossy sensor sink, scenario event, gain slot); every telemetry record is checked as it
// is drained, and each fault's first evidence is timed.

#include <cstdint>
#include <string>
#include <vector>

#include "tests/fault_campaign/fault_expectations.hpp"
#include "tests/fault_campaign/fault_schedule.hpp"

namespace midaas::campaign {

struct Detection {
  Fault fault;
  std::int64_t until_step = 0;      // evidence counts up to here: the next fault's start
  std::int64_t detected_step = -1;  // first record that shows it; -1: none
  // From here the fault can show, and its bound counts: its start, or for a frozen surface the
  // first step its command is a position threshold away from where it froze (a surface that is
  // not asked to move cannot be told from a frozen one).
  std::int64_t observable_step = -1;
};

struct CampaignResult {
  std::int64_t steps = 0;
  double period_s = 0.0;
  std::vector<Detection> detections;
  std::vector<Expectation> expectations;  // by FaultKind
  std::vector<std::string> failures;      // broken promises, each with its step
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_withheld = 0;  // steps the ECU had no new valid command
  std::uint64_t good_sets = 0, bad_sets = 0;
  bool flight_stable = false;
  std::string consistency;  // the sensor consistency check's summary
};

struct CampaignOptions {
  std::uint64_t seed = 1;
  double seconds = 120.0;
};

CampaignResult fly_campaign(const CampaignOptions& options);

}  // namespace midaas::campaign

#pragma once
// The adaptation thread's reports as JSON, one object per line of the run log (and the shape a
// ground station receives): `midaas report` reads them back.

#include <nlohmann/json.hpp>

#include "adapt/adaptation/adaptation_ports.hpp"
#include "adapt/adaptation/cycle_report.hpp"

namespace midaas::adaptation {

nlohmann::json to_json(const CycleReport& report);  // "event": "cycle"
nlohmann::json to_json(const GuardEvent& event);    // "event": "rollback"

}  // namespace midaas::adaptation

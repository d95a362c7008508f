#pragma once
// The campaign's faults that happen in the aircraft (a sensor unit reading NaN, stuck or biased,
// a surface freezing) become plant_sim scenario events at their step, each followed by its
// restore or release.

#include <vector>

#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "tests/fault_campaign/fault_schedule.hpp"

namespace midaas::campaign {

void add_plant_events(plant::Scenario& scenario, const std::vector<Fault>& faults,
                      const plant::AircraftModel& model, double period_s);

}  // namespace midaas::campaign

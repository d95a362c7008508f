#pragma once
// The campaign's faults that happen in the aircraft (a sensor unit reading NaN, stuck or biased,
// a surface freezing) become plant_sim scenario events at their step, each followed by its
// restore or release.

#include <cstddef>
#include <vector>

#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "tests/fault_campaign/fault_schedule.hpp"

namespace midaas::campaign {

// The offset a sensor-bias fault adds to `channel`: a few times its normal motion, by quantity.
double sensor_bias(const plant::AircraftModel& model, std::size_t channel, double sign);

void add_plant_events(plant::Scenario& scenario, const std::vector<Fault>& faults,
                      const plant::AircraftModel& model, double period_s);

}  // namespace midaas::campaign

#include "tests/fault_campaign/fault_events.hpp"

#include <algorithm>

namespace midaas::campaign {

double sensor_bias(const plant::AircraftModel& m, std::size_t channel, double sign) {
  const int q = m.channels[channel].quantity_index;
  return sign * (q < 3 ? 0.02 : (q < 6 ? 0.5 : 2.0));  // rad/s, m/s, m/s^2
}

void add_plant_events(plant::Scenario& s, const std::vector<Fault>& faults,
                      const plant::AircraftModel& m, double period) {
  using T = plant::ScenarioEvent::Type;
  for (const Fault& f : faults) {
    plant::ScenarioEvent on;
    on.time_s = static_cast<double>(f.step) * period;
    on.field = "campaign";
    plant::ScenarioEvent off = on;
    off.time_s = static_cast<double>(f.step + f.duration) * period;
    switch (f.kind) {
      case FaultKind::kSensorNan:
      case FaultKind::kSensorStuck:
      case FaultKind::kSensorBias:
        on.type = f.kind == FaultKind::kSensorNan     ? T::sensor_nan
                  : f.kind == FaultKind::kSensorStuck ? T::sensor_stuck
                                                      : T::sensor_bias;
        on.channel = m.channels[f.target].name;
        if (f.kind == FaultKind::kSensorBias)
          on.value = sensor_bias(m, f.target, f.sign);
        off.type = T::sensor_restore;
        off.channel = on.channel;
        break;
      case FaultKind::kSurfaceFrozen:
        on.type = T::freeze_surface;  // where it stands
        on.surface = static_cast<plant::Surface>(f.target);
        off.type = T::release_surface;
        off.surface = on.surface;
        break;
      default:
        continue;
    }
    s.events.push_back(on);
    s.events.push_back(off);
  }
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
}

}  // namespace midaas::campaign

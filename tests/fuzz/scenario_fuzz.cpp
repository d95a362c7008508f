// Simulator scenarios (plant_sim/sim/scenario): parse_scenario on JSON text.
#include <algorithm>
#include <cmath>

#include "plant_sim/sim/scenario.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"

namespace midaas::test {
namespace {

constexpr const char* kSource = "scenario.json";

// What ScenarioRunner and the simulator take for granted (scenario.hpp, plant_sim/README.md).
std::string check_scenario(const plant::Scenario& s) {
  const plant::SimulatorOptions& o = s.options;
  if (!(o.rate_hz > 0) || !std::isfinite(o.rate_hz) || o.substeps < 1)
    return "simulator rate or substeps out of range";
  for (double v : {s.noise_rate, s.noise_velocity, s.noise_accel, s.excitation.rms_rad,
                   s.turbulence.sigma_m_s}) {
    if (!std::isfinite(v) || v < 0)
      return "a noise, excitation or turbulence level is negative or not finite";
  }
  for (const auto& [name, n] : s.channel_noise) {
    if (!std::isfinite(n.sigma) || n.sigma < 0 || !std::isfinite(n.bias))
      return "channel noise of '" + name + "' is negative or not finite";
  }
  for (const plant::PilotSegment& p : s.pilot) {
    if (!std::isfinite(p.start_s) || !std::isfinite(p.end_s) || !(p.end_s > p.start_s) ||
        !std::isfinite(p.amplitude))
      return "a pilot segment's times or amplitude are not finite with end after start";
  }
  const auto by_time = [](const auto& a, const auto& b) { return a.time_s < b.time_s; };
  if (!std::is_sorted(s.events.begin(), s.events.end(), by_time))
    return "events are not sorted by time";
  for (const plant::ScenarioEvent& e : s.events) {
    if (!std::isfinite(e.time_s) || e.time_s < 0)
      return e.field + ": time is negative or not finite";
    if (e.value && !std::isfinite(*e.value))
      return e.field + ": value is not finite";
  }
  return "";
}

}  // namespace

std::string fuzz_scenario(const std::uint8_t* data, std::size_t size) {
  return judge_text(data, size, kSource, plant::parse_scenario, check_scenario);
}

}  // namespace midaas::test

#pragma once
// Scenario files (JSON; format in plant_sim/README.md): what a simulator run does over time —
// configuration and condition, seed and rate, excitation, turbulence, sensor noise, pilot task
// segments, and timed events (faults, configuration change, damage). Errors name the file, the
// line (syntax) or the field path (e.g. "run.json: events[2].surface: unknown surface ...").
// ScenarioRunner builds every model a scenario needs up front and applies events at their time.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plant_sim/aircraft/aircraft_config.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/sim/pilot_task.hpp"
#include "plant_sim/sim/simulator.hpp"

namespace midaas::plant {

struct ScenarioEvent {
  enum class Type {
    freeze_surface,
    float_surface,
    release_surface,
    sensor_dropout,
    sensor_stuck,
    sensor_nan,
    sensor_bias,
    sensor_restore,
    configuration,
    condition,
    damage
  } type = Type::freeze_surface;
  double time_s = 0;
  std::string field;  // "events[i]" for error messages
  Surface surface = Surface::stabilator;
  std::optional<double> value;  // frozen position / stuck value / bias offset
  std::string channel;          // sensor name, or "all"
  std::string configuration;
  FlightCondition condition;  // a named one of the aircraft's, or altitude and Mach of its own
  DamageSpec damage;
};

struct ChannelNoise {
  double sigma = 0, bias = 0;
};

struct Scenario {
  std::string source;
  std::string configuration, condition;  // "" = the aircraft's defaults
  DamageSpec damage;
  SimulatorOptions options;
  ExcitationSettings excitation;
  double excitation_start_s = 0, excitation_end_s = 1e300;
  TurbulenceSettings turbulence;
  double noise_rate = 0, noise_velocity = 0, noise_accel = 0;  // sigma by quantity
  double bias_rate = 0, bias_velocity = 0, bias_accel = 0;
  std::map<std::string, ChannelNoise> channel_noise;  // per-channel overrides
  std::vector<PilotSegment> pilot;
  std::vector<ScenarioEvent> events;  // sorted by time
};

Result<Scenario> parse_scenario(const std::string& json_text, const std::string& source);
Result<Scenario> load_scenario(const std::filesystem::path& file);

class ScenarioRunner {
 public:
  // configuration / condition override the scenario's when not empty.
  static Result<ScenarioRunner> create(const AircraftConfig& aircraft, const Scenario& scenario,
                                       const std::string& configuration = "",
                                       const std::string& condition = "");
  // Applies the events due at the current time, adds pilot commands to `extra`, steps.
  const SensorFrame& step(const Commands& extra);
  Simulator& simulator() { return sim_; }
  const Simulator& simulator() const { return sim_; }
  const Scenario& scenario() const { return scenario_; }
  Commands last_pilot() const { return last_pilot_; }

 private:
  ScenarioRunner(Simulator sim, Scenario scenario)
      : sim_(std::move(sim)), scenario_(std::move(scenario)) {}
  void apply(const ScenarioEvent& e);
  Simulator sim_;
  Scenario scenario_;
  PilotTask pilot_;
  std::vector<int> event_model_;    // model index per event (configuration / damage)
  std::vector<int> event_channel_;  // channel per event (-1 = all)
  std::size_t next_event_ = 0;
  Commands last_pilot_;
};

}  // namespace midaas::plant

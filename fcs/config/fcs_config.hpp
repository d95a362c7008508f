#pragma once
// Every number a user tunes in the flight computer, read from one JSON file
// (fcs/config/fcs.json documents each default). Loaded before start(); the loop only reads it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fcs/config/dimensions.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

// One PI axis (roll or pitch): rate command from the stick, PI on the rate error.
struct PiAxisConfig {
  double stick_to_rate = 0.0;     // rad/s of commanded body rate per unit stick
  double stick_to_surface = 0.0;  // command shaping: surface units per unit stick (feed-forward)
  double kp = 0.0;                // surface units per rad/s of rate error
  double ki = 0.0;                // surface units per rad of integrated rate error
};

struct SasConfig {
  bool enabled = true;
  // Sensor channel indices the SAS reads (in the sensor sample).
  std::size_t roll_rate_channel = 0;   // cg_p
  std::size_t pitch_rate_channel = 1;  // cg_q
  std::size_t yaw_rate_channel = 2;    // cg_r
  std::size_t speed_channel = 3;       // cg_u
  PiAxisConfig roll;
  PiAxisConfig pitch;
  // Yaw damper: rudder = stick_to_surface * stick - yaw_damper_gain * washout(r).
  double yaw_damper_gain = 0.0;
  double yaw_washout_tau_s = 1.0;
  double rudder_stick_to_surface = 0.0;
  // Auto-throttle: throttle = trim + kp (speed_ref - u) + ki * integral.
  bool auto_throttle = true;
  double speed_ref = 0.0;
  double throttle_kp = 0.0;
  double throttle_ki = 0.0;
  double throttle_trim = 0.0;
};

struct InputLimit {
  double min = -1.0;
  double max = 1.0;
  double rate = 1.0;  // per second
};

struct HealthConfig {
  double sensor_stale_s = 0.02;      // sample older than this: every channel flagged stale
  double sensor_abs_limit = 1.0e3;   // |y| beyond this: channel flagged out of range
  double sensor_stuck_s = 0.25;      // value repeated exactly this long: stuck (0: no check)
  double feedback_timeout_s = 0.05;  // no feedback frame from an actuator node for this long
  double frozen_position_threshold = 0.005;  // |model - measured| position
  double frozen_rate_threshold = 0.05;       // |model - measured| rate, per second
  double frozen_window_s = 0.02;             // disagreement must persist this long
  // A feedback frame may trail the command by this much more than one step: an ECU samples on
  // its own clock, so over a bus its frame lands a step late now and then (at most
  // kMaxFeedbackLagSteps loop periods).
  double frozen_feedback_lag_s = 0.004;
  double actuator_bandwidth_rad_s = 75.0;  // natural frequency of the nominal actuator model
  double actuator_damping = 0.7;           // damping ratio of the nominal actuator model
  bool sas_only_on_fault = false;          // true: a surface fault drops all MIDAAS gains
  // Analytic redundancy between the sensors (health/sensor_consistency_monitor.hpp), designed
  // on these nominal models, the configurations the aircraft may be in (.mat/.json with A B C D,
  // Bw Dw if they have them; the first's sensor_noise; paths as given, like gains.gain_file);
  // none: no check.
  std::vector<std::string> sensor_consistency_models;
  double sensor_consistency_hz = 2.0;      // low-pass cut-off: below the structural modes
  double sensor_consistency_sigma = 30.0;  // flag above this statistic (channel noise units)
  double sensor_consistency_s = 0.02;      // ... held this long
};

struct GainConfig {
  double fade_time_s = 1.0;  // linear blend old -> new gain set
  std::string gain_file;     // .mat with G (inputs x sensors); empty: SAS only
};

// Identification excitation at the surface commands (fcs/excitation): off until the adaptation
// thread asks for a level, and never while a surface is flagged.
struct ExcitationConfig {
  double bandwidth_hz = 12.0;  // low-pass cut-off: covers the structural band to be identified
  double max_rms_rad = 0.02;   // amplitude budget: no request gets more per surface
  std::uint64_t seed = 1;
};

struct LoopConfig {
  double period_s = 0.004;
  int cpu = 1;
  int priority = 80;
  std::size_t sensor_count = 81;
  // Fly even when SCHED_FIFO, the CPU pin or mlockall is refused (development hosts only):
  // each refusal is then printed as a warning instead of stopping midaas-fcs.
  bool allow_non_rt = false;
};

struct TransportConfig {
  std::string can_interface = "vcan0";
  int dds_domain = 0;
  std::string telemetry_file = "fcs_telemetry.csv";
};

struct FcsConfig {
  LoopConfig loop;
  SasConfig sas;
  std::array<InputLimit, kInputs> limits{};
  HealthConfig health;
  GainConfig gains;
  ExcitationConfig excitation;
  TransportConfig transport;
};

// The loop steps that cover `seconds` (rounded up; a quotient a rounding error above a whole
// number counts as that number): how the health checks turn their durations into steps.
inline std::size_t steps_covering(double seconds, double period_s) {
  return static_cast<std::size_t>(std::max(0.0, std::ceil(seconds / period_s - 1e-9)));
}

// Reads and validates a config file; a missing key keeps its default, a wrong type or an
// impossible value is an error naming the file and the key.
Result<FcsConfig> load_fcs_config(const std::filesystem::path& file);
// The same from JSON text (tests and embedded defaults); `where` names the source in errors.
Result<FcsConfig> parse_fcs_config(const std::string& json_text, const std::string& where);

}  // namespace midaas::fcs

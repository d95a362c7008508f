#pragma once
// The sensor consistency check's basis (fcs/health/sensor_consistency_monitor.hpp), designed on
// nominal models before the loop starts (composition root only: it uses adapt/lti and the
// envelope's model reader).

#include <Eigen/Dense>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adapt/lti/low_band_span.hpp"
#include "fcs/config/fcs_config.hpp"
#include "fcs/health/sensor_consistency_monitor.hpp"
#include "platform/core/result.hpp"

namespace midaas::fcs {

// noise: each sensor's noise RMS (a model's sensor_noise). The span of the sensors' response
// below health.sensor_consistency_hz, from every input and disturbance of every model, in
// noise units.
Result<SensorConsistencyBasis> sensor_consistency_basis(
    const std::vector<lti::DisturbedModel>& models, const Eigen::VectorXd& noise,
    const HealthConfig& config);
struct SensorConsistencyDesign {
  SensorConsistencyBasis basis;
  std::string summary;  // describe() with the model's output names
};
// The same from the model files in health.sensor_consistency_models, the first with `sensors`
// outputs and its sensor_noise, the others with its outputs; none listed: the check is off
// (nullopt). Errors name the file. Every composition root (midaas-fcs, midaas fly, midaas bench
// loop) calls this before the loop starts and hands the basis to
// FlightLoop::use_sensor_consistency.
Result<std::optional<SensorConsistencyDesign>> configured_sensor_consistency(
    const HealthConfig& config, std::size_t sensors);

// The smallest bias on `channel` the check flags once the low-pass has settled, in the channel's
// units (+inf for a channel with no redundancy in the low band).
double smallest_flagged_bias(const SensorConsistencyBasis& basis, const HealthConfig& config,
                             std::size_t channel);
// One line for the run log: rank, channels covered, and those that are not (by name when given).
std::string describe(const SensorConsistencyBasis& basis, const HealthConfig& config,
                     const std::vector<std::string>& names);

}  // namespace midaas::fcs

#include "fcs/app/sensor_consistency_setup.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "adapt/envelope/nominal_model_file.hpp"
#include "adapt/lti/model_file.hpp"

namespace midaas::fcs {
namespace {

// A channel this close to the span has no redundancy worth a statistic (its residual would be
// rounding error divided by almost nothing).
constexpr double kMinOutside = 1e-6;

}  // namespace

Result<SensorConsistencyBasis> sensor_consistency_basis(
    const std::vector<lti::DisturbedModel>& models, const Eigen::VectorXd& noise,
    const HealthConfig& config) {
  const auto p = static_cast<std::size_t>(noise.size());
  if (p > kMaxSensors) {
    return make_error("sensor consistency", "the model has " + std::to_string(p) +
                                                " outputs, more than the loop's " +
                                                std::to_string(kMaxSensors));
  }
  lti::LowBandSpanOptions o;
  o.band_hz = config.sensor_consistency_hz;
  auto span = lti::low_band_span(models, noise, o);
  if (!span.ok())
    return span.error();
  const Eigen::MatrixXd& P = span.value().basis;
  const auto r = static_cast<std::size_t>(P.cols());
  if (r > kMaxConsistencyRank) {
    return make_error("sensor consistency",
                      "the sensors' response below " + std::to_string(o.band_hz) + " Hz spans " +
                          std::to_string(r) + " directions, more than the check holds (" +
                          std::to_string(kMaxConsistencyRank) + "): lower sensor_consistency_hz");
  }
  SensorConsistencyBasis b;
  b.sensors = p;
  b.rank = r;
  for (std::size_t i = 0; i < p; ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    b.inv_noise[i] = 1.0 / noise(row);
    const double outside = span.value().outside(row);
    b.inv_parity_rms[i] = outside > kMinOutside ? 1.0 / std::sqrt(outside) : 0.0;
    for (std::size_t c = 0; c < r; ++c)
      b.basis[c * p + i] = P(row, static_cast<Eigen::Index>(c));
  }
  return b;
}

Result<std::optional<SensorConsistencyDesign>> configured_sensor_consistency(
    const HealthConfig& config, std::size_t sensors) {
  if (config.sensor_consistency_models.empty())
    return std::optional<SensorConsistencyDesign>();
  // Read as the envelope reads its nominal models: each with the first one's outputs (count
  // and names), its disturbances and declarations, a discrete one made continuous.
  const std::string where = "health.sensor_consistency_models";
  const std::string& first = config.sensor_consistency_models.front();
  auto reference = lti::read_model(first);
  if (!reference.ok())
    return make_error(where + " " + first, reference.error().message);
  if (static_cast<std::size_t>(reference->outputs()) != sensors) {
    return make_error(where + " " + first, "has " + std::to_string(reference->outputs()) +
                                               " outputs; the loop has " + std::to_string(sensors) +
                                               " sensors");
  }
  std::vector<lti::DisturbedModel> models;
  Eigen::VectorXd noise;
  for (const std::string& file : config.sensor_consistency_models) {
    auto n = envelope::read_nominal_model(where, file, reference.value());
    if (!n.ok())
      return n.error();
    if (models.empty()) {
      noise = n->activity.sensor_noise;
      if (noise.size() == 0 || (noise.array() <= 0.0).any()) {
        return make_error(where + " " + file,
                          "needs sensor_noise, a positive noise RMS for every sensor "
                          "(the check's statistic is in noise units)");
      }
    }
    models.push_back({std::move(n->sys), std::move(n->disturbances)});
  }
  auto basis = sensor_consistency_basis(models, noise, config);
  if (!basis.ok())
    return make_error(where, basis.error().message);
  SensorConsistencyDesign design{basis.value(), ""};
  design.summary = describe(design.basis, config, reference->output_names);
  return std::optional<SensorConsistencyDesign>(std::move(design));
}

double smallest_flagged_bias(const SensorConsistencyBasis& basis, const HealthConfig& config,
                             std::size_t channel) {
  // The statistic of a settled bias b is b sqrt(q) / noise.
  const double per_noise = basis.inv_parity_rms[channel];  // 1 / sqrt(q)
  return per_noise > 0.0 ? config.sensor_consistency_sigma * per_noise / basis.inv_noise[channel]
                         : std::numeric_limits<double>::infinity();
}

std::string describe(const SensorConsistencyBasis& basis, const HealthConfig& config,
                     const std::vector<std::string>& names) {
  std::string missing;
  std::size_t covered = 0;
  for (std::size_t i = 0; i < basis.sensors; ++i) {
    if (basis.inv_parity_rms[i] > 0.0) {
      ++covered;
    } else {
      missing += " " + (i < names.size() ? names[i] : std::to_string(i));
    }
  }
  char band[32];
  std::snprintf(band, sizeof band, "%g", config.sensor_consistency_hz);
  return "sensor consistency: " + std::to_string(basis.rank) + " low-band directions below " +
         band + " Hz, " + std::to_string(covered) + " of " + std::to_string(basis.sensors) +
         " channels covered" + (missing.empty() ? "" : "; not covered:" + missing);
}

}  // namespace midaas::fcs

#include "fcs/app/sensor_consistency_setup.hpp"

#include <cmath>
#include <limits>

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
  std::vector<lti::DisturbedModel> models;
  Eigen::VectorXd noise;
  for (const std::filesystem::path file : config.sensor_consistency_models) {
    const auto where = "health.sensor_consistency_models " + file.string();
    auto sys = lti::read_model(file);
    if (!sys.ok())
      return sys.error();
    if (static_cast<std::size_t>(sys.value().outputs()) != sensors) {
      return make_error(where, "has " + std::to_string(sys.value().outputs()) +
                                   " outputs; the loop has " + std::to_string(sensors) +
                                   " sensors");
    }
    auto disturbances = lti::read_disturbances(file, sys.value());
    if (!disturbances.ok())
      return disturbances.error();
    if (models.empty()) {
      auto activity = lti::read_activity_model(file, sys.value(), disturbances.value().count());
      if (!activity.ok())
        return activity.error();
      noise = activity.value().sensor_noise;
      if (noise.size() == 0 || (noise.array() <= 0.0).any()) {
        return make_error(where,
                          "needs sensor_noise, a positive noise RMS for every sensor "
                          "(the check's statistic is in noise units)");
      }
    }
    models.push_back({std::move(sys).value(), std::move(disturbances).value()});
  }
  auto basis = sensor_consistency_basis(models, noise, config);
  if (!basis.ok()) {
    return make_error("health.sensor_consistency_models", basis.error().message);
  }
  SensorConsistencyDesign design{basis.value(), ""};
  design.summary = describe(design.basis, config, models.front().sys.output_names);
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
  return "sensor consistency: " + std::to_string(basis.rank) + " low-band directions below " +
         std::to_string(config.sensor_consistency_hz) + " Hz, " + std::to_string(covered) + " of " +
         std::to_string(basis.sensors) + " channels covered" +
         (missing.empty() ? "" : "; not covered:" + missing);
}

}  // namespace midaas::fcs

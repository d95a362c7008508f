#include "plant_sim/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "adapt/lti/discretize.hpp"
#include "plant_sim/aircraft/try.hpp"

namespace midaas::plant {
namespace {

// Distinct, fixed streams per purpose from one seed (splitmix64 finaliser).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t purpose) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (purpose + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

Result<Simulator::Discrete> Simulator::discretise(const AircraftModel& model, double h) {
  auto d = lti::c2d(lti::with_disturbance_inputs(model.continuous, model.gust_disturbances()), h);
  if (!d)
    return d.error();
  Discrete out{model, d->A, d->B, model.continuous.C, model.continuous.D, model.gust_feedthrough};
  return out;
}

Result<Simulator> Simulator::create(const AircraftModel& model, const SimulatorOptions& options) {
  if (!(options.rate_hz > 0 && options.rate_hz <= 100000)) {
    return make_error("simulator", "rate_hz must be in (0, 100000]");
  }
  if (options.substeps < 1 || options.substeps > 1000) {
    return make_error("simulator", "substeps must be in [1, 1000]");
  }
  if (model.continuous.inputs() != kInputCount) {
    return make_error("simulator", "the model must have 4 inputs (3 surfaces + throttle)");
  }
  Simulator sim;
  sim.options_ = options;
  PLANT_TRY(d, discretise(model, 1.0 / (options.rate_hz * options.substeps)));
  sim.models_.push_back(std::move(d));
  const auto n = model.continuous.states(), p = model.continuous.outputs();
  sim.x_ = Eigen::VectorXd::Zero(n);
  sim.x_next_ = Eigen::VectorXd::Zero(n);
  sim.y_ = Eigen::VectorXd::Zero(p);
  sim.frame_.values = Eigen::VectorXd::Zero(p);
  sim.frame_.valid.assign(static_cast<std::size_t>(p), 1);
  sim.sensor_fault_.assign(static_cast<std::size_t>(p), SensorFault::none);
  sim.fault_value_ = Eigen::VectorXd::Zero(p);
  sim.noise_sigma_ = Eigen::VectorXd::Zero(p);
  sim.noise_bias_ = Eigen::VectorXd::Zero(p);
  sim.reset();
  return sim;
}

Result<int> Simulator::add_model(const AircraftModel& model) {
  const AircraftModel& first = models_.front().model;
  if (model.continuous.states() != first.continuous.states() ||
      model.continuous.outputs() != first.continuous.outputs() ||
      model.continuous.inputs() != first.continuous.inputs()) {
    return make_error("simulator", "an added model must have the same states, inputs, outputs");
  }
  PLANT_TRY(d, discretise(model, 1.0 / (options_.rate_hz * options_.substeps)));
  models_.push_back(std::move(d));
  return static_cast<int>(models_.size()) - 1;
}

Status Simulator::switch_model(int index) {
  if (index < 0 || index >= static_cast<int>(models_.size())) {
    return make_error("simulator", "no model with index " + std::to_string(index));
  }
  active_ = index;
  return {};
}

void Simulator::reset() {
  x_.setZero();
  step_ = 0;
  active_ = 0;
  u_.setZero();
  gust_.setZero();
  frozen_ = {};
  floating_ = {};
  std::fill(sensor_fault_.begin(), sensor_fault_.end(), SensorFault::none);
  frame_.values.setZero();
  std::fill(frame_.valid.begin(), frame_.valid.end(), std::uint8_t{1});
  frame_.time = 0;
  frame_.step = 0;
  rng_excitation_.seed(derive_seed(options_.seed, 1));
  rng_gust_.seed(derive_seed(options_.seed, 2));
  rng_noise_.seed(derive_seed(options_.seed, 3));
  for (auto& f : excitation_filters_)
    f.reset();
  for (auto& f : gust_filters_)
    f.reset();
}

void Simulator::freeze_surface(Surface s, std::optional<double> position) {
  const auto i = static_cast<std::size_t>(s);
  const StateLayout& L = model().layout;
  frozen_[i] = true;
  floating_[i] = false;
  frozen_at_[i] = position.value_or(x_(L.surface_position(s)));
  // At rest at the frozen position: with the command held there the actuator stays exactly.
  x_(L.surface_position(s)) = frozen_at_[i];
  x_(L.surface_rate(s)) = 0.0;
}

void Simulator::float_surface(Surface s) {
  const auto i = static_cast<std::size_t>(s);
  frozen_[i] = false;
  floating_[i] = true;
}

void Simulator::release_surface(Surface s) {
  const auto i = static_cast<std::size_t>(s);
  frozen_[i] = false;
  floating_[i] = false;
}

void Simulator::set_sensor_fault(int channel, SensorFault fault, std::optional<double> value) {
  if (channel < 0 || channel >= static_cast<int>(sensor_fault_.size()))
    return;
  const auto c = static_cast<std::size_t>(channel);
  sensor_fault_[c] = fault;
  if (fault == SensorFault::stuck)
    fault_value_(channel) = value.value_or(frame_.values(channel));
  if (fault == SensorFault::bias)
    fault_value_(channel) = value.value_or(0.0);
  if (fault != SensorFault::dropout)
    frame_.valid[c] = 1;
}

Status Simulator::set_excitation(const ExcitationSettings& settings) {
  if (!(settings.rms_rad >= 0 && settings.rms_rad < 0.2)) {
    return make_error("excitation", "rms_rad must be in [0, 0.2)");
  }
  excitation_ = settings;
  if (settings.rms_rad > 0) {
    for (auto& f : excitation_filters_) {
      PLANT_TRY(made,
                make_excitation_filter(settings.rms_rad, settings.bandwidth_hz, frame_period()));
      f = made;
    }
  }
  return {};
}

Status Simulator::set_turbulence(const TurbulenceSettings& settings) {
  turbulence_ = settings;
  if (settings.sigma_m_s > 0) {
    const double V = model().air.airspeed;
    for (int k = 0; k < 3; ++k) {
      PLANT_TRY(made, make_dryden_filter(k == 0, settings.sigma_m_s, settings.scale_length_m, V,
                                         frame_period()));
      gust_filters_[static_cast<std::size_t>(k)] = made;
    }
  }
  return {};
}

void Simulator::set_sensor_noise(const Eigen::VectorXd& sigma, const Eigen::VectorXd& bias) {
  if (sigma.size() == noise_sigma_.size())
    noise_sigma_ = sigma;
  if (bias.size() == noise_bias_.size())
    noise_bias_ = bias;
}

SurfaceState Simulator::surface(Surface s) const {
  const StateLayout& L = model().layout;
  const auto i = static_cast<std::size_t>(s);
  return {x_(L.surface_position(s)), x_(L.surface_rate(s)), u_(static_cast<int>(s)), frozen_[i],
          floating_[i]};
}

void Simulator::apply_surface_modes(Eigen::Vector4d& u) const {
  const AircraftModel& m = model();
  const StateLayout& L = m.layout;
  for (int s = 0; s < kSurfaceCount; ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (frozen_[i]) {
      u(s) = frozen_at_[i];
    } else if (floating_[i]) {
      // Servo lost: choose the command that makes the actuator model behave as a lightly
      // restrained surface (wf, zf) about its zero-hinge-moment angle.
      const auto surf = static_cast<Surface>(s);
      const double pos = x_(L.surface_position(surf)), rate = x_(L.surface_rate(surf));
      const double wa = m.actuators[i].natural_frequency_rad_s, za = m.actuators[i].damping;
      const double wf = options_.float_frequency_rad_s, zf = options_.float_damping;
      // An all-moving stabilator weathervanes to zero local incidence (alpha = w / V).
      const double target =
          surf == Surface::stabilator ? -x_(StateLayout::w) / m.air.airspeed : 0.0;
      u(s) = pos + (wf * wf / (wa * wa)) * (target - pos) +
             (2 * za * wa - 2 * zf * wf) / (wa * wa) * rate;
    }
  }
}

void Simulator::clamp_actuators() {
  const AircraftModel& m = model();
  const StateLayout& L = m.layout;
  for (int s = 0; s < kSurfaceCount; ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (frozen_[i]) {
      // Exactly at rest: the ZOH step of the decoupled actuator block leaves round-off only.
      x_(L.surface_position(static_cast<Surface>(s))) = frozen_at_[i];
      x_(L.surface_rate(static_cast<Surface>(s))) = 0.0;
      continue;
    }
    const auto surf = static_cast<Surface>(s);
    const ActuatorConfig& a = m.actuators[i];
    double& pos = x_(L.surface_position(surf));
    double& rate = x_(L.surface_rate(surf));
    rate = std::clamp(rate, -a.rate_limit_rad_s, a.rate_limit_rad_s);
    if (pos > a.position_max_rad) {
      pos = a.position_max_rad;
      rate = std::min(rate, 0.0);
    } else if (pos < a.position_min_rad) {
      pos = a.position_min_rad;
      rate = std::max(rate, 0.0);
    }
  }
}

const SensorFrame& Simulator::step(const Commands& commands) {
  const Discrete& d = models_[static_cast<std::size_t>(active_)];
  for (int s = 0; s < kSurfaceCount; ++s) {
    const auto i = static_cast<std::size_t>(s);
    double c = commands.surface[i];
    if (excitation_enabled_ && excitation_.rms_rad > 0 && excitation_.surfaces[i]) {
      c += excitation_filters_[i].step(rng_excitation_);
    }
    const ActuatorConfig& a = d.model.actuators[i];
    u_(s) = std::clamp(c, a.position_min_rad, a.position_max_rad);
  }
  u_(3) = commands.throttle;
  if (turbulence_.sigma_m_s > 0) {
    for (int k = 0; k < 3; ++k)
      gust_(k) = gust_filters_[static_cast<std::size_t>(k)].step(rng_gust_);
  }
  Eigen::Vector4d ue = u_;
  for (int sub = 0; sub < options_.substeps; ++sub) {
    ue = u_;
    apply_surface_modes(ue);
    w_.head<4>() = ue;
    w_.tail<3>() = gust_;
    x_next_.noalias() = d.Ad * x_;
    x_next_.noalias() += d.Bd * w_;
    x_.swap(x_next_);
    clamp_actuators();
  }
  for (int s = 0; s < kSurfaceCount; ++s)
    u_(s) = ue(s);
  ++step_;

  y_.noalias() = d.C * x_;
  y_.noalias() += d.D * ue;
  y_.noalias() += d.DG * gust_;
  const auto p = y_.size();
  const bool noisy = noise_sigma_.any();
  for (Eigen::Index i = 0; i < p; ++i) {
    double v = y_(i) + noise_bias_(i);
    if (noisy)
      v += noise_sigma_(i) * rng_noise_.normal();
    const auto c = static_cast<std::size_t>(i);
    switch (sensor_fault_[c]) {
      case SensorFault::none:
        frame_.values(i) = v;
        break;
      case SensorFault::dropout:
        frame_.valid[c] = 0;
        break;  // value holds the last sample
      case SensorFault::stuck:
        frame_.values(i) = fault_value_(i);
        break;
      case SensorFault::bias:
        frame_.values(i) = v + fault_value_(i);
        break;
      case SensorFault::nan:
        frame_.values(i) = std::numeric_limits<double>::quiet_NaN();
        break;
    }
  }
  frame_.time = time();
  frame_.step = step_;
  return frame_;
}

}  // namespace midaas::plant

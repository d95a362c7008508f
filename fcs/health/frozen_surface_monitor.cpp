#include "fcs/health/frozen_surface_monitor.hpp"

#include <algorithm>

namespace midaas::fcs {
namespace {

// xdot = [0 1; -wn^2 -2 zeta wn] x + [0; wn^2] u over one step, by RK4 with fine substeps: the
// transition matrix is computed once at configure time, so its cost does not matter and it is
// exact to rounding for any step the loop uses.
void discretise(double wn, double zeta, double dt, double phi[2][2], double gamma[2]) {
  const auto rhs = [&](const double x[2], double u, double out[2]) {
    out[0] = x[1];
    out[1] = -wn * wn * x[0] - 2.0 * zeta * wn * x[1] + wn * wn * u;
  };
  const auto propagate = [&](double x[2], double u) {
    const int n = 2000;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      double k1[2], k2[2], k3[2], k4[2], t[2];
      rhs(x, u, k1);
      t[0] = x[0] + 0.5 * h * k1[0];
      t[1] = x[1] + 0.5 * h * k1[1];
      rhs(t, u, k2);
      t[0] = x[0] + 0.5 * h * k2[0];
      t[1] = x[1] + 0.5 * h * k2[1];
      rhs(t, u, k3);
      t[0] = x[0] + h * k3[0];
      t[1] = x[1] + h * k3[1];
      rhs(t, u, k4);
      x[0] += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      x[1] += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
  };
  double e0[2] = {1.0, 0.0};
  double e1[2] = {0.0, 1.0};
  double g[2] = {0.0, 0.0};
  propagate(e0, 0.0);
  propagate(e1, 0.0);
  propagate(g, 1.0);
  phi[0][0] = e0[0];
  phi[1][0] = e0[1];
  phi[0][1] = e1[0];
  phi[1][1] = e1[1];
  gamma[0] = g[0];
  gamma[1] = g[1];
}

}  // namespace

void FrozenSurfaceMonitor::configure(const HealthConfig& config, double dt_s) {
  pos_threshold_ = config.frozen_position_threshold;
  rate_threshold_ = config.frozen_rate_threshold;
  window_steps_ = static_cast<std::uint32_t>(
      std::max<std::size_t>(1, steps_covering(config.frozen_window_s, dt_s)));
  lag_steps_ = std::min(kMaxFeedbackLagSteps, steps_covering(config.frozen_feedback_lag_s, dt_s));
  discretise(config.actuator_bandwidth_rad_s, config.actuator_damping, dt_s, phi_, gamma_);
  primed_ = false;
  frozen_.fill(false);
  count_.fill(0);
}

bool FrozenSurfaceMonitor::disagrees(std::size_t i, std::size_t lag, double position,
                                     double rate) const {
  const std::size_t k = (newest_ + kHistory - lag) % kHistory;
  return std::fabs(model_pos_[k][i] - position) > pos_threshold_ &&
         std::fabs(model_rate_[k][i] - rate) > rate_threshold_;
}

void FrozenSurfaceMonitor::update(const std::array<double, kSurfaces>& sent,
                                  const std::array<double, kSurfaces>& measured_position,
                                  const std::array<double, kSurfaces>& measured_rate,
                                  const std::array<bool, kSurfaces>& fresh) {
  if (!primed_) {  // start the model, and its history, where the surfaces are
    model_pos_.fill(measured_position);
    model_rate_.fill(measured_rate);
    primed_ = true;
    return;
  }
  const std::size_t previous = newest_;
  newest_ = (newest_ + 1) % kHistory;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const double x0 = model_pos_[previous][i];
    const double x1 = model_rate_[previous][i];
    model_pos_[newest_][i] = phi_[0][0] * x0 + phi_[0][1] * x1 + gamma_[0] * sent[i];
    model_rate_[newest_][i] = phi_[1][0] * x0 + phi_[1][1] * x1 + gamma_[1] * sent[i];
    if (!fresh[i] || frozen_[i]) {
      continue;
    }
    bool disagree = true;
    for (std::size_t lag = 0; lag <= lag_steps_ && disagree; ++lag) {
      disagree = disagrees(i, lag, measured_position[i], measured_rate[i]);
    }
    count_[i] = disagree ? count_[i] + 1 : 0;
    if (count_[i] >= window_steps_) {
      frozen_[i] = true;
    }
  }
}

}  // namespace midaas::fcs

#include "plant_sim/sim/noise_filters.hpp"

#include <cmath>
#include <numbers>

#include "adapt/lti/discretize.hpp"
#include "plant_sim/aircraft/turbulence.hpp"

namespace midaas::plant {

Result<DiscreteNoiseFilter> DiscreteNoiseFilter::create(const Eigen::Matrix2d& A,
                                                        const Eigen::Vector2d& B,
                                                        const Eigen::RowVector2d& C, double Ts) {
  lti::StateSpace ss;
  ss.A = A;
  ss.B = B;
  ss.C = C;
  ss.D = Eigen::MatrixXd::Zero(1, 1);
  auto d = lti::c2d(ss, Ts);
  if (!d)
    return d.error();
  DiscreteNoiseFilter f;
  f.Ad_ = d->A;
  // Unit-PSD white noise held over Ts has variance 1/Ts.
  f.Bd_ = d->B.col(0) / std::sqrt(Ts);
  f.C_ = C;
  return f;
}

double DiscreteNoiseFilter::step(Random& rng) {
  const double out = gain_ * C_.dot(x_);
  x_ = Ad_ * x_ + Bd_ * rng.normal();
  return out;
}

double DiscreteNoiseFilter::stationary_rms() const {
  // Stein equation P = Ad P Ad' + Bd Bd' by doubling (converges for |eig(Ad)| < 1).
  Eigen::Matrix2d P = Bd_ * Bd_.transpose(), Ak = Ad_;
  for (int i = 0; i < 40; ++i) {
    P += Ak * P * Ak.transpose();
    Ak = Ak * Ak;
  }
  return std::sqrt(std::max(0.0, (C_ * P * C_.transpose())(0, 0)));
}

Result<DiscreteNoiseFilter> make_excitation_filter(double rms, double bandwidth_hz, double Ts) {
  if (!(bandwidth_hz > 0 && bandwidth_hz < 0.5 / Ts)) {
    return make_error("excitation", "bandwidth_hz must be in (0, Nyquist)");
  }
  const double w = 2 * std::numbers::pi * bandwidth_hz;
  Eigen::Matrix2d A;
  A << 0, 1, -w * w, -std::sqrt(2.0) * w;
  auto f = DiscreteNoiseFilter::create(A, Eigen::Vector2d(0, w * w), Eigen::RowVector2d(1, 0), Ts);
  if (!f)
    return f.error();
  const double r = f->stationary_rms();
  f->set_gain(r > 0 ? rms / r : 0.0);
  return f;
}

Result<DiscreteNoiseFilter> make_dryden_filter(bool longitudinal, double sigma, double L, double V,
                                               double Ts) {
  if (!(sigma >= 0 && L > 0 && V > 0))
    return make_error("turbulence", "need sigma >= 0, L > 0");
  const DrydenComponent c = dryden_component(longitudinal, sigma, L, V);
  return DiscreteNoiseFilter::create(c.A, c.B, c.C, Ts);
}

}  // namespace midaas::plant

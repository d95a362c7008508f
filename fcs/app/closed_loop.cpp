#include "fcs/app/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "adapt/lti/discretize.hpp"
#include "fcs/config/dimensions.hpp"

namespace midaas::fcs {

SasLinearModel sas_linear_model(const SasConfig& c, double dt, std::size_t sensors) {
  enum : Eigen::Index { kRollI = 0, kPitchI, kSpeedI, kRPrev, kWashPrev, kStates };
  const auto p = static_cast<Eigen::Index>(sensors);
  SasLinearModel m;
  m.A = Eigen::MatrixXd::Identity(kStates, kStates);
  m.B = Eigen::MatrixXd::Zero(kStates, p);
  m.C = Eigen::MatrixXd::Zero(kInputs, kStates);
  m.D = Eigen::MatrixXd::Zero(kInputs, p);
  if (!c.enabled) {
    m.A.setZero();
    return m;
  }
  // PiLoop: I += ki dt e; u = kp e + I (after the update), with e = -y (stick centred).
  const auto pi = [&](Eigen::Index state, std::size_t channel, Eigen::Index input, double kp,
                      double ki) {
    const auto ch = static_cast<Eigen::Index>(channel);
    m.B(state, ch) = -ki * dt;
    m.C(input, state) = 1.0;
    m.D(input, ch) = -(kp + ki * dt);
  };
  pi(kRollI, c.roll_rate_channel, kAileron, c.roll.kp, c.roll.ki);
  pi(kPitchI, c.pitch_rate_channel, kStabilator, c.pitch.kp, c.pitch.ki);
  if (c.auto_throttle) {
    pi(kSpeedI, c.speed_channel, kThrottle, c.throttle_kp, c.throttle_ki);
  } else {
    m.A(kSpeedI, kSpeedI) = 0.0;
  }
  // Washout (Tustin): w = a w_prev + b (r - r_prev); rudder = -K w.
  const double tau = c.yaw_washout_tau_s;
  const double a = (2.0 * tau - dt) / (2.0 * tau + dt);
  const double b = 2.0 * tau / (2.0 * tau + dt);
  const double K = c.yaw_damper_gain;
  const auto r = static_cast<Eigen::Index>(c.yaw_rate_channel);
  m.A(kRPrev, kRPrev) = 0.0;
  m.B(kRPrev, r) = 1.0;
  m.A(kWashPrev, kWashPrev) = a;
  m.A(kWashPrev, kRPrev) = -b;
  m.B(kWashPrev, r) = b;
  m.C(kRudder, kWashPrev) = -K * a;
  m.C(kRudder, kRPrev) = K * b;
  m.D(kRudder, r) = -K * b;
  return m;
}

Result<ClosedLoopVerdict> closed_loop_verdict(const lti::StateSpace& plant, const SasConfig& sas,
                                              const Eigen::MatrixXd& G, double dt_s,
                                              double neutral_tol) {
  const Eigen::Index n = plant.states(), p = plant.outputs();
  if (plant.inputs() != kInputs) {
    return make_error("closed_loop_verdict", "the plant has " + std::to_string(plant.inputs()) +
                                                 " inputs, the loop drives " +
                                                 std::to_string(kInputs));
  }
  if (G.rows() != kInputs || G.cols() != p) {
    return make_error("closed_loop_verdict",
                      "G is " + std::to_string(G.rows()) + " x " + std::to_string(G.cols()) +
                          ", expected " + std::to_string(kInputs) + " x " + std::to_string(p));
  }
  auto d = lti::c2d(plant, dt_s);
  if (!d.ok()) {
    return d.error();
  }
  const SasLinearModel k = sas_linear_model(sas, dt_s, static_cast<std::size_t>(p));
  const Eigen::Index nz = k.A.rows();
  // u = Kx x + Kz z with y = C x + D u: u = (I - Dk' D)^-1 (Dk' C x + Ck z), Dk' = Dk - G.
  const Eigen::MatrixXd Dk = k.D - G;
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(kInputs, kInputs) - Dk * plant.D;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    return make_error("closed_loop_verdict", "the loop is algebraically ill-posed (I - K D)");
  }
  const Eigen::MatrixXd Kx = lu.solve(Dk * plant.C);
  const Eigen::MatrixXd Kz = lu.solve(k.C);
  // y = (C + D Kx) x + D Kz z
  const Eigen::MatrixXd Yx = plant.C + plant.D * Kx;
  const Eigen::MatrixXd Yz = plant.D * Kz;
  Eigen::MatrixXd Acl(n + nz, n + nz);
  Acl.topLeftCorner(n, n) = d->A + d->B * Kx;
  Acl.topRightCorner(n, nz) = d->B * Kz;
  Acl.bottomLeftCorner(nz, n) = k.B * Yx;
  Acl.bottomRightCorner(nz, nz) = k.A + k.B * Yz;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(Acl, false);
  if (es.info() != Eigen::Success) {
    return make_error("closed_loop_verdict", "eigenvalues of the closed loop did not converge");
  }
  ClosedLoopVerdict v;
  std::complex<double> worst = 0.0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> z = es.eigenvalues()(i);
    v.poles.push_back(z);
    if (std::abs(z - 1.0) < neutral_tol) {
      ++v.neutral;
      continue;
    }
    if (std::abs(z) > v.spectral_radius) {
      v.spectral_radius = std::abs(z);
      worst = z;
    }
  }
  v.stable = v.spectral_radius < 1.0;
  if (!v.stable) {
    const std::complex<double> s = std::log(worst) / dt_s;
    char text[200];
    std::snprintf(text, sizeof text,
                  "closed-loop pole |z| = %.6f (s = %.4f %+.4fj, %.3f Hz) outside the unit circle",
                  std::abs(worst), s.real(), s.imag(),
                  std::abs(s.imag()) / (2.0 * std::numbers::pi));
    v.reason = text;
  }
  return v;
}

Result<std::vector<std::complex<double>>> track_closed_loop_poles(
    const lti::StateSpace& plant, const SasConfig& sas, const Eigen::MatrixXd& G, double dt_s,
    const std::vector<std::complex<double>>& seeds, int steps) {
  std::vector<std::complex<double>> current = seeds;
  const int n = G.isZero(0.0) ? 0 : std::max(steps, 1);
  for (int k = 0; k <= n; ++k) {
    const double alpha = n == 0 ? 0.0 : static_cast<double>(k) / n;
    auto v = closed_loop_verdict(plant, sas, alpha * G, dt_s);
    if (!v.ok()) {
      return v.error();
    }
    std::vector<std::complex<double>> s;
    for (const auto z : v->poles) {
      s.push_back(std::log(z) / dt_s);
    }
    std::vector<bool> taken(s.size(), false);
    for (auto& c : current) {
      std::size_t best = s.size();
      for (std::size_t i = 0; i < s.size(); ++i) {
        if (taken[i] || s[i].imag() <= 0.0) {
          continue;
        }
        if (best == s.size() || std::abs(s[i] - c) < std::abs(s[best] - c)) {
          best = i;
        }
      }
      if (best == s.size()) {
        return make_error("track_closed_loop_poles", "no closed-loop pole left to continue a seed");
      }
      taken[best] = true;
      c = s[best];
    }
  }
  return current;
}

}  // namespace midaas::fcs
